# The run's discovery data in a tshark capture (capture_discovery.sh; docs/inspect.md): every topic of
# idl/pursuit.idl with its type name, QoS and this vendor's type description, in a private network namespace.
add_test(NAME dds.wireshark_discovery COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/capture_discovery.sh
         --exe $<TARGET_FILE:pursuit> --vendor ${PURSUIT_DDS})
set_tests_properties(dds.wireshark_discovery PROPERTIES LABELS "integration;dds" TIMEOUT 180 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)
