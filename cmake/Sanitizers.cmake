# ARAMIS_SANITIZE=address -> ASan + UBSan; =thread -> TSan. Applied globally so
# that every project target and test is instrumented. ARAMIS_SANITIZER_LINK_OPTIONS: what a program linking the
# installed (instrumented) layer libraries needs too; the exported targets carry it (cmake/AramisLayers.cmake).
if(ARAMIS_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  set(ARAMIS_SANITIZER_LINK_OPTIONS -fsanitize=address,undefined)
  # Under ASan Eigen switches to its own aligned allocator (an offset inside a malloc'ed block), while the
  # prebuilt liborocos-kdl uses plain malloc/free. Eigen's out-of-line allocation functions of our binaries then
  # interpose libkdl's (the dynamic linker binds its calls to ours): KDL frees with free() what our instance
  # allocated with the offset ("attempting free on address which was not malloc()-ed" in the KDL reference
  # test). ASan's malloc is 16-byte aligned on x86-64, which is all Eigen's SSE code needs, so the ASan build
  # keeps Eigen on malloc/free as every other build and libkdl do.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
elseif(ARAMIS_SANITIZE STREQUAL "thread")
  # -Wno-tsan: GCC warns that TSan does not model std::atomic_thread_fence (the seqlock's fences); every
  # shared word there is an atomic, so TSan has nothing to misreport, and the warning would fail -Werror.
  # -Wno-null-dereference: at -O1 with TSan's instrumentation GCC 12 loses track of nlohmann::json's non-null
  # object pointer in json::value(key, default) and reports a "potential null pointer dereference" inside the
  # library header (json.hpp is_string/is_boolean); the main and ASan builds keep the warning as an error.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan -Wno-null-dereference)
  add_link_options(-fsanitize=thread)
  set(ARAMIS_SANITIZER_LINK_OPTIONS -fsanitize=thread)
elseif(NOT ARAMIS_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ARAMIS_SANITIZE must be '', 'address' or 'thread', not '${ARAMIS_SANITIZE}'")
endif()
