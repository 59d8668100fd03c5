// libbtfx_mpi_traffic.so: a PMPI profiling layer that counts, per rank, the bytes each MPI call of a program hands
// to MPI and gets back, and prints them at MPI_Finalize: the "bytes per pass" of docs/scale-out.md#measured,
// measured. Load it into any MPI program without rebuilding it:
//   mpirun -np 2 -x LD_PRELOAD=build/benchmarks/libbtfx_mpi_traffic.so build/examples/btfx-mpi import-images …
// Counted: point to point (Send, Recv), collectives (Bcast, Allgather, Allgatherv, Allreduce: what this rank
// contributes as sent, what it gets from the other ranks as received) and MPI-IO writes. Not counted: the
// MPI library's own forwarding inside a collective (a tree broadcast's inner hops), which is its business.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>

namespace {

struct counter {
  unsigned long long calls = 0, sent = 0, received = 0;
};
counter send_recv, bcast, gather, reduce, file_write;

unsigned long long bytes(int count, MPI_Datatype type) {
  int size = 0;
  PMPI_Type_size(type, &size);
  return (unsigned long long)count * (unsigned long long)size;
}

int comm_rank(MPI_Comm comm) {
  int r = 0;
  PMPI_Comm_rank(comm, &r);
  return r;
}

void print(const char* name, const counter& c, int rank) {
  if (c.calls == 0) return;
  std::fprintf(stderr, "btfx_mpi_traffic: rank %d: %-10s %8llu calls, sent %14llu B, received %14llu B\n", rank, name,
               c.calls, c.sent, c.received);
}

}  // namespace

extern "C" {

int MPI_Send(const void* buf, int count, MPI_Datatype type, int dest, int tag, MPI_Comm comm) {
  ++send_recv.calls, send_recv.sent += bytes(count, type);
  return PMPI_Send(buf, count, type, dest, tag, comm);
}

int MPI_Recv(void* buf, int count, MPI_Datatype type, int source, int tag, MPI_Comm comm, MPI_Status* status) {
  MPI_Status own;
  MPI_Status* s = status == MPI_STATUS_IGNORE ? &own : status;
  const int rc = PMPI_Recv(buf, count, type, source, tag, comm, s);
  int got = 0;
  PMPI_Get_count(s, type, &got);
  ++send_recv.calls, send_recv.received += bytes(got, type);
  return rc;
}

int MPI_Bcast(void* buf, int count, MPI_Datatype type, int root, MPI_Comm comm) {
  ++bcast.calls;
  (comm_rank(comm) == root ? bcast.sent : bcast.received) += bytes(count, type);
  return PMPI_Bcast(buf, count, type, root, comm);
}

int MPI_Allgather(const void* sbuf, int scount, MPI_Datatype stype, void* rbuf, int rcount, MPI_Datatype rtype,
                  MPI_Comm comm) {
  int n = 1;
  PMPI_Comm_size(comm, &n);
  ++gather.calls, gather.sent += bytes(scount, stype), gather.received += bytes(rcount, rtype) * (unsigned)(n - 1);
  return PMPI_Allgather(sbuf, scount, stype, rbuf, rcount, rtype, comm);
}

int MPI_Allgatherv(const void* sbuf, int scount, MPI_Datatype stype, void* rbuf, const int rcounts[],
                   const int displs[], MPI_Datatype rtype, MPI_Comm comm) {
  int n = 1;
  PMPI_Comm_size(comm, &n);
  const int me = comm_rank(comm);
  ++gather.calls, gather.sent += bytes(scount, stype);
  for (int r = 0; r < n; ++r)
    if (r != me) gather.received += bytes(rcounts[r], rtype);
  return PMPI_Allgatherv(sbuf, scount, stype, rbuf, rcounts, displs, rtype, comm);
}

int MPI_Allreduce(const void* sbuf, void* rbuf, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm) {
  ++reduce.calls, reduce.sent += bytes(count, type), reduce.received += bytes(count, type);
  return PMPI_Allreduce(sbuf, rbuf, count, type, op, comm);
}

int MPI_File_write_at(MPI_File fh, MPI_Offset offset, const void* buf, int count, MPI_Datatype type,
                      MPI_Status* status) {
  ++file_write.calls, file_write.sent += bytes(count, type);
  return PMPI_File_write_at(fh, offset, buf, count, type, status);
}

int MPI_Finalize(void) {
  const int rank = comm_rank(MPI_COMM_WORLD);
  print("send/recv", send_recv, rank);
  print("bcast", bcast, rank);
  print("allgather", gather, rank);
  print("allreduce", reduce, rank);
  print("file write", file_write, rank);
  const unsigned long long sent = send_recv.sent + bcast.sent + gather.sent + reduce.sent;
  const unsigned long long received = send_recv.received + bcast.received + gather.received + reduce.received;
  std::fprintf(stderr, "btfx_mpi_traffic: rank %d: total      sent %llu B, received %llu B, wrote %llu B\n", rank, sent,
               received, file_write.sent);
  return PMPI_Finalize();
}

}  // extern "C"
