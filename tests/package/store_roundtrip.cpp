// Opens an SQLite store through the installed core (the schema applies on open) and reads its version back.
#include <cstdio>
#include <exception>
#include <string>

#include "aramis/model/json_reader.hpp"
#include "aramis/storage/store.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: store_roundtrip FILE.sqlite\n");
    return 2;
  }
  try {
    const auto store = aramis::storage::openStore(std::string("sqlite:") + argv[1]);
    std::printf("store schema %d, package data %s\n", store->schemaVersion(), ARAMIS_PACKAGE_DATA_DIR);
    return store->schemaVersion() > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "store_roundtrip: %s\n", e.what());
    return 1;
  }
}
