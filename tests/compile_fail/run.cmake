# Compiles each case (it must fail) and checks that the compiler output contains the concept check's
# message, so a user who gets a policy wrong reads what to write, not a template backtrace (search_temporary:
# the deleted `build(const constraint_matrix&&)` a temporary would pick).
# -DCXX=compiler -DFLAGS="include flags" -DDIR=this folder
separate_arguments(flags UNIX_COMMAND "${FLAGS}")
set(cases
  "search_policy.cpp|is not a SearchPolicy: it needs `void build(const constraint_matrix&)` and `void query("
  "feature_extractor.cpp|is not a FeatureExtractor: it needs static name(), weight(const feature_params&), dimensions("
  "column_source.cpp|the type is not a ColumnSource: it needs `index_t rows() const`"
  "scene.cpp|not a Scene: it needs `surface_point at(double x, double y) const`"
  "scan_device.cpp|btfx: not a ScanDevice: it needs the member `std::string name() const` (docs/concepts.md#scandevice)"
  "search_temporary.cpp|constraint_matrix&&)")
foreach(c ${cases})
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} file)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${c}" ${start} -1 expected)
  execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only ${flags} ${DIR}/${file}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${file} compiled, but it must be rejected")
  endif()
  string(FIND "${err}" "${expected}" at)
  if(at LESS 0)
    message(FATAL_ERROR "${file}: the diagnostic lacks\n  ${expected}\ngot:\n${err}")
  endif()
  message(STATUS "${file}: rejected with the documented message")
endforeach()
