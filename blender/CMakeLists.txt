# The Blender add-on (docs/blender.md): build/<tree>/blender/isubd_blender.zip carries the
# add-on and the Python package with its compiled core, for Preferences > Add-ons > Install;
# ctest runs it in headless Blender when Debian's blender is there.
set(stage "${CMAKE_CURRENT_BINARY_DIR}/stage")
set(zip "${CMAKE_CURRENT_BINARY_DIR}/isubd_blender.zip")
file(GLOB ISUBD_BLENDER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/isubd_blender/*.py")
add_custom_command(
    OUTPUT "${zip}"
    COMMAND ${CMAKE_COMMAND} -E rm -rf "${stage}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${stage}/isubd_blender/isubd"
    COMMAND ${CMAKE_COMMAND} -E copy ${ISUBD_BLENDER_SOURCES} "${stage}/isubd_blender/"
    COMMAND ${CMAKE_COMMAND} -E copy ${ISUBD_PYTHON_SOURCES} "$<TARGET_FILE:isubd_python>"
            "${stage}/isubd_blender/isubd/"
    COMMAND ${CMAKE_COMMAND} -E chdir "${stage}" ${CMAKE_COMMAND} -E tar cf "${zip}" --format=zip
            isubd_blender
    DEPENDS ${ISUBD_BLENDER_SOURCES} ${ISUBD_PYTHON_SOURCES} isubd_python
    COMMENT "Packing the Blender add-on ${zip}")
add_custom_target(isubd_blender_zip ALL DEPENDS "${zip}")

find_program(ISUBD_BLENDER blender)
if(ISUBD_BUILD_TESTS AND ISUBD_BLENDER AND NOT ISUBD_SANITIZE)
    # From the source tree: the operator against `isubd refine`, creases, materials, live
    # updates, a refused mesh, and a Cycles render compared with its golden.
    add_test(NAME Blender.AddOn
             COMMAND ${ISUBD_BLENDER} -b --factory-startup --python-exit-code 1
                     --python "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_addon.py" --
                     --addon-dir "${CMAKE_CURRENT_SOURCE_DIR}" --cli "$<TARGET_FILE:isubd_cli>"
                     --render "${CMAKE_CURRENT_BINARY_DIR}/suzanne-cycles.png")
    set_tests_properties(Blender.AddOn PROPERTIES TIMEOUT 600
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=2")
    if(TARGET isubd_image_compare)
        add_test(NAME Blender.CyclesRenderMatchesGolden
                 COMMAND isubd_image_compare "${CMAKE_CURRENT_BINARY_DIR}/suzanne-cycles.png"
                         "${CMAKE_CURRENT_SOURCE_DIR}/tests/suzanne-cycles.png"
                         "${CMAKE_CURRENT_BINARY_DIR}/suzanne-cycles-diff.png"
                         --tolerance 12 --max-fraction 0.01)
        set_tests_properties(Blender.CyclesRenderMatchesGolden PROPERTIES DEPENDS Blender.AddOn)
    endif()
    # The live-update benchmark on a few moves: keeps it working, asserts nothing on time.
    add_test(NAME Blender.LiveBenchSmoke
             COMMAND ${ISUBD_BLENDER} -b --factory-startup --python-exit-code 1
                     --python "${PROJECT_SOURCE_DIR}/bench/blender_live_bench.py" --
                     --addon-dir "${CMAKE_CURRENT_SOURCE_DIR}" --smoke)
    set_tests_properties(Blender.LiveBenchSmoke PROPERTIES TIMEOUT 300
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_NUM_THREADS=2")
    # From the zip, as a user installs it: into a scratch user-scripts directory.
    add_test(NAME Blender.InstallFromZip
             COMMAND ${CMAKE_COMMAND} -E env
                     "BLENDER_USER_SCRIPTS=${CMAKE_CURRENT_BINARY_DIR}/user-scripts"
                     ${ISUBD_BLENDER} -b --factory-startup --python-exit-code 1
                     --python "${CMAKE_CURRENT_SOURCE_DIR}/tests/install_zip.py" -- "${zip}")
    set_tests_properties(Blender.InstallFromZip PROPERTIES TIMEOUT 300)
endif()
