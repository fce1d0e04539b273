# Compute kernels. generic/ is the specification: plain loops, one kernel per file, named after the
# function without its ISA suffix; optimised variants are tested against it.
add_library(xfeat_kernels STATIC
  generic/f32_add.cc
  generic/f32_avgpool4x4s4.cc
  generic/f32_conv1x1.cc
  generic/f32_conv3x3s1p1.cc
  generic/f32_conv3x3s1p1_wino4x4.cc
  generic/f32_conv3x3s2p1.cc
  generic/f32_instance_norm.cc
  generic/f32_l2norm_channels.cc
  generic/f32_linear.cc
  generic/f32_lk_iterate.cc
  generic/f32_lk_template.cc
  generic/f32_pyramid_down2.cc
  generic/f32_resize_bilinear.cc
  generic/f32_resize_bilinear_scaled.cc
  generic/f32_scharr_gradients.cc
  generic/f32_sigmoid.cc
  generic/f32_softmax_heatmap8.cc
  generic/f32_space_to_depth8.cc
  generic/u8_to_f32.cc
  isa_support.cc
)
target_include_directories(xfeat_kernels PRIVATE ${PROJECT_SOURCE_DIR})

# NEON variants (arm/, one kernel per file, runtime/kernels/arm/kernels_neon.h), compiled only for
# aarch64 targets; the generated graph calls them when XFEAT_ISA is neon (cmake/GeneratedModel.cmake).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_xfeat_neon_kernels
    arm/f32_add__neon_x16.cc
    arm/f32_conv1x1__neon_8x12.cc
    arm/f32_conv3x3s1p1__neon_8x12.cc
    arm/f32_conv3x3s2p1__neon_8x12.cc
    arm/f32_l2norm_channels__neon_x16.cc
    arm/f32_linear__neon_8x8.cc
    arm/f32_resize_bilinear__neon_x4.cc
    arm/f32_resize_bilinear_scaled__neon_x4.cc
    arm/f32_scharr_gradients__neon_x8.cc
    arm/f32_softmax_heatmap8__neon_rr2_p5_x4.cc
    arm/f32_space_to_depth8__neon_x4.cc)
  set(_xfeat_neon_scheduled_kernels
    arm/f32_conv3x3s1p1_wino4x4__neon_8x12.cc
    arm/f32_instance_norm__neon_x16.cc
    arm/f32_instance_norm_apply__neon_x16.cc
    arm/f32_instance_norm_partials__neon_x16.cc
    arm/f32_lk_iterate__neon_x4.cc
    arm/f32_lk_template__neon_x4.cc)
  target_sources(xfeat_kernels PRIVATE ${_xfeat_neon_kernels} ${_xfeat_neon_scheduled_kernels})
  # GCC 12's pre-allocation scheduler hoists the tile loops' loads until the live q registers no
  # longer fit and the allocator adds moves to the hot loop (67 instructions per 48 fmla, not 61);
  # and loop distribution turns the panel's short row copies into memcpy/memset calls, whose
  # dispatch costs more than the copy (3x the packing instructions).
  set_source_files_properties(${_xfeat_neon_kernels} PROPERTIES
    COMPILE_OPTIONS "-fno-schedule-insns;-fno-tree-loop-distribute-patterns")
  # The Winograd, instance norm and Lucas–Kanade kernels keep GCC's pre-allocation scheduler: their
  # loops are chains of dependent FP operations, which the in-order A53 runs at a third of its
  # issue rate unless independent ones are interleaved (-fno-schedule-insns: 85 estimated cycles
  # per 29-instruction Winograd row transform, resource bound 14.5; 150 per 43-instruction step of
  # the Lucas–Kanade window sums, resource bound 21.5; 92 per 16 pixels of the instance norm's
  # squares, 37 scheduled).
  set_source_files_properties(${_xfeat_neon_scheduled_kernels} PROPERTIES
    COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
  # The resize is bit-exact with the generic kernel by issuing exactly the fused multiply-adds GCC
  # makes of the generic one (kernels_neon.h): nothing else in it may be fused.
  set_property(SOURCE arm/f32_resize_bilinear_scaled__neon_x4.cc APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)
endif()

# AVX-512F variants (x86/, runtime/kernels/x86/kernels_avx512.h), compiled for x86-64 targets with
# AVX-512F enabled in these files only; the generated graph calls them when XFEAT_ISA is avx512,
# and refuses to run on a CPU without it (runtime/kernels/isa_support.h).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_xfeat_avx512_kernels
    x86/f32_conv1x1__avx512f_8x32.cc
    x86/f32_conv3x3s1p1__avx512f_8x32.cc
    x86/f32_conv3x3s1p1_wino4x4__avx512f_16x16.cc
    x86/f32_instance_norm__avx512f_x32.cc
    x86/f32_instance_norm_apply__avx512f_x32.cc
    x86/f32_instance_norm_partials__avx512f_x32.cc
    x86/f32_resize_bilinear__avx512f_x16.cc
    x86/f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16.cc
    x86/f32_space_to_depth8__avx512f_x16.cc
    x86/f32_conv3x3s2p1__avx512f_8x32.cc)
  target_sources(xfeat_kernels PRIVATE ${_xfeat_avx512_kernels})
  # GCC 12's avx512fintrin.h initialises _mm512_undefined_ps() from itself, which
  # -Wmaybe-uninitialized reports in every _mm512_max_ps/_mm512_min_ps, and -Wuninitialized where
  # they are inlined into a loop (GCC bug 105593, fixed in 13).
  set_source_files_properties(${_xfeat_avx512_kernels} PROPERTIES COMPILE_OPTIONS
    "-mavx512f;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized;-Wno-uninitialized>")
  # Bit-exact with the generic resize, which x86-64's baseline builds without FMA: nothing fused.
  set_property(SOURCE x86/f32_resize_bilinear__avx512f_x16.cc APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)
endif()
