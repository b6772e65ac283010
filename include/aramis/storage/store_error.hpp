#pragma once
// Errors of the recording and knowledge-base store. Every message names the
// store by its masked URL (passwords replaced by ***), never the credentials.
#include <stdexcept>
#include <string>

namespace aramis::storage {

class StoreError : public std::runtime_error {
 public:
  enum class Kind {
    kBadUrl,          // the URL does not follow docs/formats/database.md
    kUnreachable,     // no server answers, or the connection was lost
    kBadCredentials,  // the server refused the user or password
    kSchemaVersion,   // the store was written by a newer ARAMIS (schema version above ours)
    kForeignSchema,   // the database holds tables that are not an ARAMIS store
    kNotFound,        // a trajectory, plan, task, ... that does not exist
    kBadInput,        // a value the schema cannot hold (duplicate name, bad record)
    kIo,              // the local file system failed (SQLite file, recorder spool)
    kQuery,           // any other error reported by the database
  };
  StoreError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

const char* kindName(StoreError::Kind kind);

}  // namespace aramis::storage
