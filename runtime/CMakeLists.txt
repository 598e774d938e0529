set(BACKSUB_EIGEN_ABI EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
file(GLOB BACKSUB_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(backsub ${BACKSUB_RUNTIME_SOURCES})
add_library(backsub::backsub ALIAS backsub)
target_include_directories(backsub PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(backsub PUBLIC backsub::generated Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_features(backsub PUBLIC cxx_std_17)
# One layout of Eigen's types and one heap scheme on both sides of the library boundary, whatever
# instruction set the library or an application is compiled for (-mavx2, -march=native):
# backsub/eigen_abi.h says why each is needed.
target_compile_definitions(backsub PUBLIC ${BACKSUB_EIGEN_ABI})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp PROPERTIES
  COMPILE_DEFINITIONS BACKSUB_VERSION="${PROJECT_VERSION}")
# The integrators' loops over the state (RK4's stages, the finiteness check: Eigen's loops over a
# dynamic vector, one packet per iteration) unrolled: the same operations in fewer instructions.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/integrators.cpp PROPERTIES
  COMPILE_OPTIONS -funroll-loops)
set_target_properties(backsub PROPERTIES POSITION_INDEPENDENT_CODE ON)
backsub_strict_warnings(backsub)
set_target_properties(backsub PROPERTIES EXPORT_NAME backsub)

# The SIMD kernels (the batch rollout's and the derivative path's effector lanes): one file per
# instruction set, the only files compiled with that set's flags; the library picks one at run
# time (simd.h, docs/simd-dispatch.md). Each file renames xsimd's namespace, so that no inline
# function of xsimd compiled for AVX2 can be the copy the linker keeps for another file; Eigen's
# alignment stays that of the generic files (16 bytes), so that every type both kinds of file see
# has one layout. No FMA contraction (CONTRACT: -ffp-contract=fast instead, for the one object
# whose results are not promised bit for bit): every target's batch computes the same bits. The
# targets are collected in the global property BACKSUB_SIMD_KERNEL_TARGETS (OBJECT_ONLY: a file
# that is part of another target's table, not a target), every object in
# BACKSUB_SIMD_KERNEL_OBJECTS; the tests iterate them.
function(backsub_simd_kernel arch flags)
  cmake_parse_arguments(PARSE_ARGV 2 KERNEL "OBJECT_ONLY;CONTRACT" "" "")
  add_library(backsub_simd_${arch} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/src/simd/kernel_${arch}.cpp)
  if(KERNEL_CONTRACT)
    set(_contract -ffp-contract=fast)
  else()
    set(_contract -ffp-contract=off)
  endif()
  target_compile_options(backsub_simd_${arch} PRIVATE ${flags} ${_contract})
  target_compile_definitions(backsub_simd_${arch} PRIVATE
    xsimd=backsub_xsimd_${arch} ${BACKSUB_EIGEN_ABI})
  target_link_libraries(backsub_simd_${arch} PRIVATE backsub::generated Eigen3::Eigen xsimd)
  target_include_directories(backsub_simd_${arch} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set_target_properties(backsub_simd_${arch} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  backsub_strict_warnings(backsub_simd_${arch})
  target_sources(backsub PRIVATE $<TARGET_OBJECTS:backsub_simd_${arch}>)
  set_property(GLOBAL APPEND PROPERTY BACKSUB_SIMD_KERNEL_OBJECTS ${arch})
  if(NOT KERNEL_OBJECT_ONLY)
    set_property(GLOBAL APPEND PROPERTY BACKSUB_SIMD_KERNEL_TARGETS ${arch})
  endif()
endfunction()
backsub_simd_kernel(sse2 -msse2)
backsub_simd_kernel(avx2 -mavx2)
# AVX-512's batch rollout (its effector lanes are AVX2's: simd.cpp). Eigen refuses -mavx512f
# without -mfma; with -ffp-contract=off nothing is fused (xsimd's avx512 has no fma of its own).
# GCC 12 warns falsely inside its own avx512fintrin.h (the _mm512_undefined_* values, used
# uninitialized on purpose, reach our code inlined); clang has no -Wmaybe-uninitialized.
backsub_simd_kernel(avx512 "-mavx512f;-mavx512cd;-mavx512dq;-mavx512bw;-mavx2;-mfma;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
# AVX2's effector lanes (simd.cpp joins them to the batch rollout of kernel_avx2.cpp).
backsub_simd_kernel(avx2_fma "-mavx2;-mfma" OBJECT_ONLY CONTRACT)
target_link_libraries(backsub PRIVATE Threads::Threads)
