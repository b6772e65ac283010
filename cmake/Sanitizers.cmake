# ARAMIS_SANITIZE=address -> ASan + UBSan; =thread -> TSan. Applied globally so
# that every project target and test is instrumented.
if(ARAMIS_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(ARAMIS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT ARAMIS_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ARAMIS_SANITIZE must be '', 'address' or 'thread', not '${ARAMIS_SANITIZE}'")
endif()
