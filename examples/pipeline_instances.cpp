// The pipeline's entry points instantiated once for btfx, btfx-mpi and example_extrapolate_pipeline, which are
// compiled with BTFX_EXTERN_PIPELINE (<btfx/pipeline/instances.hpp>).
#include <btfx/pipeline/instances.hpp>
