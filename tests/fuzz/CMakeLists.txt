# libFuzzer targets, one per reader. Built only with clang (tools/fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TANGENT_BUILD_FUZZERS needs clang (CC=clang CXX=clang++)")
endif()
foreach(target constraints spheres robot scene timestamps intrinsics calib)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tangent::perception tangent::calib tangent::constraints)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
