topomatch_layer(geodesic DEPS topomatch_mesh)
target_link_libraries(topomatch_geodesic PRIVATE TBB::tbb)
# One translation unit per instruction set for the sweep kernels; they run
# only where common/cpu.h finds the set.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(sweep_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(sweep_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
endif()
