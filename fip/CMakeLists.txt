# adas_fip: FIP frame codec, value encoding, messages, transports (Unix/TCP), start-up authentication and the
# tool-side stub library. STATIC and position independent: the generic adapter FMU links it into its shared
# library. It depends on adas_core only (errors, time), never on the master, and on OpenSSL's libcrypto for
# HMAC-SHA256 and random nonces (src/auth.cpp: hand-written crypto is how authentication gets broken).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(adas_fip STATIC
  src/auth.cpp
  src/frame.cpp
  src/values.cpp
  src/protocol.cpp
  src/transport.cpp
  src/tool.cpp
  src/in_process.cpp)
set_target_properties(adas_fip PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(adas_fip PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_fip PUBLIC adas_core Threads::Threads PRIVATE OpenSSL::Crypto)

