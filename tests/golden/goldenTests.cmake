# Two ctests per line of tests/golden/cases.txt (see there for the format): Golden.NAME
# renders through OSMesa (the default --gl), GoldenEgl.NAME through EGL's surfaceless
# platform (label egl), against the same golden. A line that names its --gl itself (the
# GPU evaluators' cases) gives only Golden.NAME.
set(ISUBD_GOLDEN_CASES "${CMAKE_CURRENT_LIST_DIR}/cases.txt")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${ISUBD_GOLDEN_CASES}")
file(STRINGS "${ISUBD_GOLDEN_CASES}" ISUBD_GOLDEN_LINES)
foreach(line IN LISTS ISUBD_GOLDEN_LINES)
    if(line MATCHES "^[ \t]*(#|$)")
        continue()
    endif()
    string(REPLACE "|" ";" fields "${line}")
    list(LENGTH fields numFields)
    if(NOT numFields EQUAL 4)
        message(FATAL_ERROR "${ISUBD_GOLDEN_CASES}: malformed line: ${line}")
    endif()
    list(GET fields 0 name)
    list(GET fields 1 golden)
    list(GET fields 2 expect)
    list(GET fields 3 arguments)
    string(STRIP "${name}" name)
    string(STRIP "${golden}" golden)
    string(STRIP "${expect}" expect)
    separate_arguments(arguments UNIX_COMMAND "${arguments}")
    set(backends osmesa egl)
    if("--gl" IN_LIST arguments)
        set(backends given)
    endif()
    foreach(backend IN LISTS backends)
        set(test Golden.${name})
        set(labels viewer)
        set(extra)
        if(backend STREQUAL "egl")
            set(test GoldenEgl.${name})
            set(labels viewer egl)
            set(extra --gl egl)
        elseif(backend STREQUAL "given")
            set(labels viewer egl)
        endif()
        add_test(NAME ${test}
                 COMMAND sh "${CMAKE_CURRENT_LIST_DIR}/runCase.sh" $<TARGET_FILE:isubd_viewer>
                         $<TARGET_FILE:isubd_image_compare> "${PROJECT_SOURCE_DIR}"
                         "${CMAKE_CURRENT_BINARY_DIR}/golden-out/${backend}" ${name} ${golden}
                         ${expect} ${arguments} ${extra})
        # Mesa's own allocations are not ours to check for leaks.
        set_tests_properties(${test} PROPERTIES LABELS "${labels}" TIMEOUT 120
                             ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
    endforeach()
endforeach()

add_test(NAME Viewer.WindowUnderXvfb
         COMMAND sh "${CMAKE_CURRENT_LIST_DIR}/windowSmoke.sh" $<TARGET_FILE:isubd_viewer>
                 $<TARGET_FILE:isubd_image_compare> "${PROJECT_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/golden-out")
set_tests_properties(Viewer.WindowUnderXvfb PROPERTIES LABELS viewer TIMEOUT 120
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
