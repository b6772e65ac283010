#pragma once
// The store URL of docs/formats/database.md:
//   sqlite:PATH                                       embedded file, created if absent
//   mysql://USER[:PASSWORD]@HOST[:PORT]/DATABASE      MySQL/MariaDB server (port 3306 by default)
// Without a password in the URL, ARAMIS_DB_PASSWORD supplies it. USER and
// PASSWORD may be percent-encoded (%40 for '@', %3A for ':', %2F for '/').
#include <string>

namespace aramis::storage {

struct StoreUrl {
  enum class Backend { kSqlite, kMysql };
  Backend backend = Backend::kSqlite;
  std::string path;  // sqlite
  std::string user, password, host, database;
  unsigned port = 3306;
  bool has_port = false;  // a :PORT was given: the connection goes over TCP even to localhost
  bool has_password = false;

  // Parses; throws StoreError(kBadUrl) naming the problem (with the URL masked).
  static StoreUrl parse(const std::string& url);
  // The URL as text with any password replaced by ***: safe for messages and logs.
  std::string masked() const;
};

// Masks the password of an unparsed URL (for messages about URLs that do not parse).
std::string maskUrl(const std::string& url);

}  // namespace aramis::storage
