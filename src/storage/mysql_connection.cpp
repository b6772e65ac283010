// SqlConnection on the MariaDB Connector/C: one TCP (or socket) connection,
// server-side prepared statements with binary parameters and results (doubles
// travel as IEEE doubles, so numbers round-trip exactly). Small timeouts let a
// dead server be detected in seconds; a lost connection is never retried here
// (the caller opens a new store: the recorder does).
#include <errmsg.h>
#include <mysql.h>
#include <mysqld_error.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <unordered_map>

#include "aramis/storage/store_url.hpp"
#include "sql_connection.hpp"

namespace aramis::storage {

namespace {

using Kind = StoreError::Kind;

constexpr unsigned kConnectTimeoutS = 2;
constexpr unsigned kReadWriteTimeoutS = 4;

Kind classify(unsigned err) {
  switch (err) {
    case ER_ACCESS_DENIED_ERROR:
    case ER_DBACCESS_DENIED_ERROR:
    case ER_TABLEACCESS_DENIED_ERROR: return Kind::kBadCredentials;
    case ER_BAD_DB_ERROR: return Kind::kNotFound;
    case CR_CONNECTION_ERROR:
    case CR_CONN_HOST_ERROR:
    case CR_UNKNOWN_HOST:
    case CR_SERVER_GONE_ERROR:
    case CR_SERVER_LOST:
    case CR_SERVER_LOST_EXTENDED:
    case CR_IPSOCK_ERROR:
    case ER_SERVER_SHUTDOWN:
    case ER_CONNECTION_KILLED: return Kind::kUnreachable;
    case ER_DUP_ENTRY:
    case ER_NO_REFERENCED_ROW_2:
    case ER_CONSTRAINT_FAILED:
    case ER_DATA_TOO_LONG: return Kind::kBadInput;
    default: return Kind::kQuery;
  }
}

class MysqlStatement final : public SqlStatement {
 public:
  MysqlStatement(MYSQL_STMT* stmt, std::string where) : stmt_(stmt), where_(std::move(where)) {
    const auto n = mysql_stmt_param_count(stmt_);
    params_.resize(n);
    binds_.assign(n, MYSQL_BIND{});
  }
  ~MysqlStatement() override {
    mysql_stmt_free_result(stmt_);
    mysql_stmt_close(stmt_);
  }

  void bindNull(int index) override { param(index).is_null = 1; }
  void bindInt(int index, std::int64_t value) override {
    Param& p = param(index);
    p.is_null = 0;
    p.type = MYSQL_TYPE_LONGLONG;
    p.i = value;
  }
  void bindDouble(int index, double value) override {
    Param& p = param(index);
    p.is_null = 0;
    p.type = MYSQL_TYPE_DOUBLE;
    p.d = value;
  }
  void bindText(int index, const std::string& value) override {
    Param& p = param(index);
    p.is_null = 0;
    p.type = MYSQL_TYPE_STRING;
    p.s = value;
  }

  void execute() override {
    mysql_stmt_free_result(stmt_);
    for (std::size_t i = 0; i < params_.size(); ++i) {
      Param& p = params_[i];
      MYSQL_BIND& b = binds_[i];
      b = MYSQL_BIND{};
      b.is_null = &p.is_null;
      b.buffer_type = p.is_null ? MYSQL_TYPE_NULL : p.type;
      if (p.type == MYSQL_TYPE_LONGLONG) {
        b.buffer = &p.i;
      } else if (p.type == MYSQL_TYPE_DOUBLE) {
        b.buffer = &p.d;
      } else {
        p.length = p.s.size();
        b.buffer = p.s.data();
        b.buffer_length = p.length;
        b.length = &p.length;
      }
    }
    if (!params_.empty() && mysql_stmt_bind_param(stmt_, binds_.data())) fail();
    if (mysql_stmt_execute(stmt_)) fail();
    affected_ = static_cast<std::int64_t>(mysql_stmt_affected_rows(stmt_));
    insert_id_ = static_cast<std::int64_t>(mysql_stmt_insert_id(stmt_));
    bindResults();
  }

  bool next() override {
    if (columns_.empty()) return false;
    const int rc = mysql_stmt_fetch(stmt_);
    if (rc == MYSQL_NO_DATA) return false;
    if (rc == 1) fail();
    return true;  // 0 or MYSQL_DATA_TRUNCATED (long text is fetched whole in getText)
  }
  bool isNull(int column) override { return col(column).is_null != 0; }
  std::int64_t getInt(int column) override {
    Column& c = col(column);
    if (c.kind == MYSQL_TYPE_LONGLONG) return c.i;
    if (c.kind == MYSQL_TYPE_DOUBLE) return static_cast<std::int64_t>(c.d);
    return std::stoll(getText(column));
  }
  double getDouble(int column) override {
    Column& c = col(column);
    if (c.kind == MYSQL_TYPE_DOUBLE) return c.d;
    if (c.kind == MYSQL_TYPE_LONGLONG) return static_cast<double>(c.i);
    return std::stod(getText(column));
  }
  std::string getText(int column) override {
    Column& c = col(column);
    if (c.is_null) return {};
    if (c.kind == MYSQL_TYPE_LONGLONG) return std::to_string(c.i);
    if (c.kind == MYSQL_TYPE_DOUBLE) return std::to_string(c.d);
    if (c.length <= c.text.size()) return std::string(c.text.data(), c.length);
    std::string whole(c.length, '\0');
    MYSQL_BIND b{};
    b.buffer_type = MYSQL_TYPE_STRING;
    b.buffer = whole.data();
    b.buffer_length = c.length;
    unsigned long got = 0;
    b.length = &got;
    if (mysql_stmt_fetch_column(stmt_, &b, static_cast<unsigned>(column), 0)) fail();
    return whole;
  }
  std::int64_t lastInsertId() override { return insert_id_; }
  std::int64_t affectedRows() override { return affected_; }

 private:
  struct Param {
    enum_field_types type = MYSQL_TYPE_NULL;
    std::int64_t i = 0;
    double d = 0.0;
    std::string s;
    unsigned long length = 0;
    my_bool is_null = 1;
  };
  struct Column {
    enum_field_types kind = MYSQL_TYPE_STRING;
    std::int64_t i = 0;
    double d = 0.0;
    std::string text;  // initial buffer; longer values are fetched whole
    unsigned long length = 0;
    my_bool is_null = 0;
    my_bool error = 0;
  };

  Param& param(int index) {
    if (index < 0 || static_cast<std::size_t>(index) >= params_.size())
      throw StoreError(Kind::kQuery, where_ + ": parameter index out of range");
    return params_[static_cast<std::size_t>(index)];
  }
  Column& col(int column) {
    if (column < 0 || static_cast<std::size_t>(column) >= columns_.size())
      throw StoreError(Kind::kQuery, where_ + ": column index out of range");
    return columns_[static_cast<std::size_t>(column)];
  }

  void bindResults() {
    columns_.clear();
    MYSQL_RES* meta = mysql_stmt_result_metadata(stmt_);
    if (!meta) return;
    const unsigned n = mysql_num_fields(meta);
    const MYSQL_FIELD* fields = mysql_fetch_fields(meta);
    columns_.resize(n);
    results_.assign(n, MYSQL_BIND{});
    for (unsigned i = 0; i < n; ++i) {
      Column& c = columns_[i];
      MYSQL_BIND& b = results_[i];
      switch (fields[i].type) {
        case MYSQL_TYPE_TINY:
        case MYSQL_TYPE_SHORT:
        case MYSQL_TYPE_LONG:
        case MYSQL_TYPE_INT24:
        case MYSQL_TYPE_LONGLONG:
        case MYSQL_TYPE_YEAR:
          c.kind = MYSQL_TYPE_LONGLONG;
          b.buffer = &c.i;
          b.is_unsigned = (fields[i].flags & UNSIGNED_FLAG) ? 1 : 0;
          break;
        case MYSQL_TYPE_FLOAT:
        case MYSQL_TYPE_DOUBLE:
          c.kind = MYSQL_TYPE_DOUBLE;
          b.buffer = &c.d;
          break;
        default:
          c.kind = MYSQL_TYPE_STRING;
          c.text.assign(256, '\0');
          b.buffer = c.text.data();
          b.buffer_length = c.text.size();
          break;
      }
      b.buffer_type = c.kind;
      b.length = &c.length;
      b.is_null = &c.is_null;
      b.error = &c.error;
    }
    mysql_free_result(meta);
    if (mysql_stmt_bind_result(stmt_, results_.data())) fail();
    if (mysql_stmt_store_result(stmt_)) fail();
  }

  [[noreturn]] void fail() {
    const unsigned err = mysql_stmt_errno(stmt_);
    throw StoreError(classify(err), where_ + ": " + mysql_stmt_error(stmt_));
  }

  MYSQL_STMT* stmt_;
  std::string where_;
  std::vector<Param> params_;
  std::vector<MYSQL_BIND> binds_;
  std::vector<Column> columns_;
  std::vector<MYSQL_BIND> results_;
  std::int64_t affected_ = 0, insert_id_ = 0;
};

class MysqlConnection final : public SqlConnection {
 public:
  explicit MysqlConnection(const StoreUrl& url) : url_(url.masked()) {
    static std::once_flag init;
    std::call_once(init, [] { mysql_library_init(0, nullptr, nullptr); });
    db_ = mysql_init(nullptr);
    if (!db_) throw StoreError(Kind::kIo, url_ + ": out of memory for a MariaDB connection");
    const unsigned connect_timeout = kConnectTimeoutS, rw_timeout = kReadWriteTimeoutS;
    mysql_options(db_, MYSQL_OPT_CONNECT_TIMEOUT, &connect_timeout);
    mysql_options(db_, MYSQL_OPT_READ_TIMEOUT, &rw_timeout);
    mysql_options(db_, MYSQL_OPT_WRITE_TIMEOUT, &rw_timeout);
    mysql_options(db_, MYSQL_SET_CHARSET_NAME, "utf8mb4");
    const my_bool no = 0;
    mysql_options(db_, MYSQL_OPT_RECONNECT, &no);
    if (url.has_port) {
      // Connector/C takes "localhost" as the Unix socket and ignores the port: a URL that names a port means
      // that server, so the connection is made over TCP.
      const unsigned tcp = MYSQL_PROTOCOL_TCP;
      mysql_options(db_, MYSQL_OPT_PROTOCOL, &tcp);
    }
    if (!mysql_real_connect(db_, url.host.c_str(), url.user.c_str(), url.has_password ? url.password.c_str() : nullptr,
                            url.database.c_str(), url.port, nullptr, 0)) {
      const unsigned err = mysql_errno(db_);
      const Kind kind = classify(err);
      std::string what = url_ + ": ";
      if (kind == Kind::kUnreachable)
        what += "server unreachable: ";
      else if (kind == Kind::kBadCredentials)
        what += "bad credentials (user or password refused): ";
      else if (kind == Kind::kNotFound)
        what += "no such database: ";
      what += mysql_error(db_);
      mysql_close(db_);
      db_ = nullptr;
      throw StoreError(kind, what);
    }
    exec("SET SESSION sql_mode = 'STRICT_ALL_TABLES,NO_ZERO_DATE,NO_ENGINE_SUBSTITUTION'");
    exec("SET SESSION TRANSACTION ISOLATION LEVEL READ COMMITTED");
  }
  ~MysqlConnection() override {
    for (auto& [sql, stmt] : bulk_) mysql_stmt_close(stmt);
    mysql_close(db_);
  }

  Dialect dialect() const override { return Dialect::kMysql; }
  std::string maskedUrl() const override { return url_; }
  void exec(const std::string& sql) override {
    if (mysql_real_query(db_, sql.data(), sql.size())) fail();
    if (MYSQL_RES* r = mysql_store_result(db_)) mysql_free_result(r);
  }
  std::unique_ptr<SqlStatement> prepare(const std::string& sql) override {
    MYSQL_STMT* stmt = mysql_stmt_init(db_);
    if (!stmt) fail();
    if (mysql_stmt_prepare(stmt, sql.data(), sql.size())) {
      const unsigned err = mysql_stmt_errno(stmt);
      const std::string why = mysql_stmt_error(stmt);
      mysql_stmt_close(stmt);
      throw StoreError(classify(err), url_ + ": cannot prepare a statement: " + why);
    }
    return std::make_unique<MysqlStatement>(stmt, url_);
  }
  std::vector<std::string> tableNames() override {
    auto s = prepare("SELECT table_name FROM information_schema.tables WHERE table_schema = DATABASE()");
    s->execute();
    std::vector<std::string> names;
    while (s->next()) names.push_back(s->getText(0));
    return names;
  }
  bool bulkExecute(const std::string& sql, const std::vector<BulkColumn>& columns, std::size_t rows) override {
    if (!bulk_supported_) return false;
    MYSQL_STMT*& stmt = bulk_[sql];
    if (!stmt) {
      stmt = mysql_stmt_init(db_);
      if (!stmt) fail();
      if (mysql_stmt_prepare(stmt, sql.data(), sql.size())) {
        const unsigned err = mysql_stmt_errno(stmt);
        const std::string why = mysql_stmt_error(stmt);
        mysql_stmt_close(stmt);
        bulk_.erase(sql);
        throw StoreError(classify(err), url_ + ": cannot prepare a statement: " + why);
      }
    }
    std::vector<MYSQL_BIND> binds(columns.size(), MYSQL_BIND{});
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const BulkColumn& c = columns[i];
      MYSQL_BIND& b = binds[i];
      // The API takes non-const pointers but only reads parameter buffers.
      if (c.ints) {
        b.buffer_type = MYSQL_TYPE_LONGLONG;
        b.buffer = const_cast<std::int64_t*>(c.ints);
      } else {
        b.buffer_type = MYSQL_TYPE_DOUBLE;
        b.buffer = const_cast<double*>(c.doubles);
      }
      b.u.indicator = const_cast<char*>(c.null_flags);
    }
    auto size = static_cast<unsigned int>(rows);
    if (mysql_stmt_attr_set(stmt, STMT_ATTR_ARRAY_SIZE, &size) || mysql_stmt_bind_param(stmt, binds.data()) ||
        mysql_stmt_execute(stmt)) {
      const unsigned err = mysql_stmt_errno(stmt);
      if (err == CR_FUNCTION_NOT_SUPPORTED) {  // a server without bulk execution (MySQL): use multi-row INSERTs
        bulk_supported_ = false;
        return false;
      }
      throw StoreError(classify(err), url_ + ": " + mysql_stmt_error(stmt));
    }
    return true;
  }

  std::size_t maxRowsPerInsert(std::size_t columns) const override {
    return std::max<std::size_t>(1, std::min<std::size_t>(1000, 65535 / columns));
  }

 private:
  [[noreturn]] void fail() {
    const unsigned err = mysql_errno(db_);
    throw StoreError(classify(err), url_ + ": " + mysql_error(db_));
  }

  std::string url_;
  MYSQL* db_ = nullptr;
  std::unordered_map<std::string, MYSQL_STMT*> bulk_;
  bool bulk_supported_ = true;
};

}  // namespace

std::unique_ptr<SqlConnection> openMysqlConnection(const StoreUrl& url) {
  return std::make_unique<MysqlConnection>(url);
}

}  // namespace aramis::storage
