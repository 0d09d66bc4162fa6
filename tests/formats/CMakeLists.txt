# Input and output formats (issue 11, sections 1 and 4), through the real jointflow-offline:
# column maps, delimiters, decimal commas, time units, the unit checks' messages, one file per
# sensor (Movella DOT exports) joined by time, and the OpenSim .mot output read by a parser
# written from the format's description. No DDS.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(t dialects unit_messages xsens_dot mot)
  add_test(NAME formats.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/formats_test.py ${t})
  set_tests_properties(formats.${t} PROPERTIES
    LABELS formats TIMEOUT 120
    ENVIRONMENT "JF_BIN_DIR=${CMAKE_BINARY_DIR}/bin;JF_DATA_DIR=${JOINTFLOW_DATA_DIR}")
endforeach()
