# The DDS-free half of `pivot tap`: a runtime type model, an XCDR1/XCDR2 decoder and encoder,
# samples typed as JSON/YAML text (tap pub), OMG IDL text
# (emit and parse) and the MCAP container. The Cyclone half lives in common/dds (pivot_dds_tap).
add_library(pivot_tap_core src/type_model.cpp src/cdr_decode.cpp src/cdr_encode.cpp src/value_text.cpp src/idl_text.cpp src/mcap.cpp src/value.cpp src/recording_player.cpp)
target_include_directories(pivot_tap_core PUBLIC include)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
target_link_libraries(pivot_tap_core PRIVATE PkgConfig::ZSTD yaml-cpp)
