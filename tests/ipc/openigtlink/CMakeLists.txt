# A loopback client built on OpenIGTLink's own ClientSocket and unpackers (CRC checked).
ius_add_test(test_igtl_server
  SOURCES igtl_server_test.cpp
  LIBS ius_igtl ius_openigtlink
  LABELS igtl)
