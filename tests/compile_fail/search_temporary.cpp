// Must not compile: a search policy refers to the constraint vectors it indexes, so building it on a temporary
// (destroyed at the end of the statement, the bug behind an earlier pca_reduced segfault) is refused.
#include <btfx/extrap/kd_search.hpp>
#include <btfx/extrap/pca_reduced.hpp>

int main() {
  btfx::constraint_matrix data = btfx::constraint_matrix::Random(16, 3);
  btfx::kd_search kd;
  kd.build(data);  // fine: data outlives kd
  btfx::pca_reduced<> reduced;
  reduced.build(data * 2.f);                     // an expression: converted to a temporary matrix, refused
  reduced.build(btfx::constraint_matrix(data));  // a temporary, refused
}
