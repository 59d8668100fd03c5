// Must not compile: the column source lacks read_columns(); the static_assert names the members to write.
#include <btfx/btf/randomized_svd.hpp>

struct no_columns {
  btfx::index_t rows() const { return 1; }
  btfx::index_t cols() const { return 1; }
};

int main() { (void)btfx::randomized_svd::compress(no_columns{}, {}); }
