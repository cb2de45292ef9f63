# Layers (#12): the bit-identity check in its fast form (tests/bitcompare.sh check): the
# canonical outputs of a fixed set of commands against the digests committed in
# tests/bitcompare.ref. An intended change of output regenerates that list:
#   tests/bitcompare.sh digest build/afsim fast > tests/bitcompare.ref
if(NOT AFSIM_SANITIZE)
  add_test(NAME bitcompare_fast
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bitcompare.sh check $<TARGET_FILE:afsim_cli>
                   ${CMAKE_CURRENT_SOURCE_DIR}/bitcompare.ref)
  set_tests_properties(bitcompare_fast PROPERTIES LABELS cli TIMEOUT 900
    ENVIRONMENT "OMP_NUM_THREADS=1;AFSIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# No function over 80 lines outside tests/ (#12): tests/funclen.py lists any that is.
add_test(NAME funclen COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/funclen.py ${PROJECT_SOURCE_DIR} 80)
set_tests_properties(funclen PROPERTIES LABELS cli TIMEOUT 60)
