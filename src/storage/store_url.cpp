// Store URLs (docs/formats/database.md); passwords never leave this file unmasked except to the driver.
#include "aramis/storage/store_url.hpp"

#include <cstdlib>

#include "aramis/storage/store_error.hpp"

namespace aramis::storage {

namespace {

constexpr const char* kSqlitePrefix = "sqlite:";
constexpr const char* kMysqlPrefix = "mysql://";

[[noreturn]] void bad(const std::string& url, const std::string& why) {
  throw StoreError(StoreError::Kind::kBadUrl,
                   "bad store URL '" + maskUrl(url) + "': " + why +
                       " (expected sqlite:PATH or mysql://USER[:PASSWORD]@HOST[:PORT]/DATABASE)");
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percentDecode(const std::string& url, const std::string& text, const char* what) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    const int hi = i + 2 < text.size() ? hexValue(text[i + 1]) : -1;
    const int lo = i + 2 < text.size() ? hexValue(text[i + 2]) : -1;
    if (hi < 0 || lo < 0) bad(url, std::string("bad %-escape in the ") + what);
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

}  // namespace

std::string maskUrl(const std::string& url) {
  const std::size_t scheme = url.find("://");
  if (scheme == std::string::npos) return url;
  const std::size_t start = scheme + 3;
  const std::size_t at = url.rfind('@');
  if (at == std::string::npos || at < start) return url;
  const std::size_t colon = url.find(':', start);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon + 1) + "***" + url.substr(at);
}

StoreUrl StoreUrl::parse(const std::string& url) {
  StoreUrl u;
  if (url.rfind(kSqlitePrefix, 0) == 0) {
    u.backend = Backend::kSqlite;
    u.path = url.substr(std::string(kSqlitePrefix).size());
    if (u.path.empty()) bad(url, "no file path after 'sqlite:'");
    if (u.path == ":memory:" || u.path.rfind("file:", 0) == 0)
      bad(url, "name a database file: an in-memory or URI database would keep nothing after the command");
    return u;
  }
  if (url.rfind(kMysqlPrefix, 0) != 0) bad(url, "unknown scheme");
  u.backend = Backend::kMysql;
  const std::string rest = url.substr(std::string(kMysqlPrefix).size());
  const std::size_t at = rest.rfind('@');
  if (at == std::string::npos) bad(url, "no USER@ before the host");
  const std::string userinfo = rest.substr(0, at);
  const std::string hostpart = rest.substr(at + 1);
  const std::size_t colon = userinfo.find(':');
  u.user = percentDecode(url, userinfo.substr(0, colon), "user");
  if (u.user.empty()) bad(url, "empty user");
  if (colon != std::string::npos) {
    u.password = percentDecode(url, userinfo.substr(colon + 1), "password");
    u.has_password = true;
  } else if (const char* env = std::getenv("ARAMIS_DB_PASSWORD")) {
    u.password = env;
    u.has_password = true;
  }
  const std::size_t slash = hostpart.find('/');
  if (slash == std::string::npos) bad(url, "no /DATABASE after the host");
  u.database = hostpart.substr(slash + 1);
  if (u.database.empty() || u.database.find_first_of("/?#") != std::string::npos)
    bad(url, "the database name must be one non-empty path segment");
  std::string hostport = hostpart.substr(0, slash);
  const std::size_t pc = hostport.rfind(':');
  if (pc != std::string::npos) {
    const std::string port = hostport.substr(pc + 1);
    char* end = nullptr;
    const unsigned long p = std::strtoul(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535) bad(url, "the port must be a number from 1 to 65535");
    u.port = static_cast<unsigned>(p);
    u.has_port = true;
    hostport.resize(pc);
  }
  if (hostport.empty()) bad(url, "empty host");
  u.host = hostport;
  return u;
}

std::string StoreUrl::masked() const {
  if (backend == Backend::kSqlite) return std::string(kSqlitePrefix) + path;
  // A password from ARAMIS_DB_PASSWORD is masked too: it never appears in text.
  return std::string(kMysqlPrefix) + user + (has_password ? ":***" : "") + "@" + host + ":" + std::to_string(port) +
         "/" + database;
}

const char* kindName(StoreError::Kind kind) {
  switch (kind) {
    case StoreError::Kind::kBadUrl: return "bad-url";
    case StoreError::Kind::kUnreachable: return "unreachable";
    case StoreError::Kind::kBadCredentials: return "bad-credentials";
    case StoreError::Kind::kSchemaVersion: return "schema-version";
    case StoreError::Kind::kForeignSchema: return "foreign-schema";
    case StoreError::Kind::kNotFound: return "not-found";
    case StoreError::Kind::kBadInput: return "bad-input";
    case StoreError::Kind::kIo: return "io";
    case StoreError::Kind::kQuery: return "query";
  }
  return "?";
}

}  // namespace aramis::storage
