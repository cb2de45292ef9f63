# The evolve layer (#12 item 2): tests/test_driver.c counts allocations after an integrator
# handle is made, through malloc, calloc and realloc wrapped at link time (ld --wrap), for
# the library's objects (linked statically) as well as the test's own.
if(TARGET test_driver)
  target_link_options(test_driver PRIVATE "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
endif()
