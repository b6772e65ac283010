#include "aramis/hal/melfa/r3_protocol.hpp"

#include <charconv>
#include <stdexcept>

namespace aramis::hal::r3 {

namespace {

std::optional<int> parseField(std::string_view s) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

bool printable(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != kLineSeparator) || u == 0x7F) return false;
  }
  return true;
}

}  // namespace

std::string formatRequest(const Request& r) {
  std::string s = std::to_string(r.robot) + ";" + std::to_string(r.slot) + ";" + r.command;
  if (s.size() > kMaxMessage)
    throw std::invalid_argument("R3 request of " + std::to_string(s.size()) + " bytes exceeds the " +
                                std::to_string(kMaxMessage) + "-byte limit: " + s.substr(0, 40) + "...");
  if (!printable(r.command)) throw std::invalid_argument("R3 request contains control characters");
  return s;
}

std::optional<Request> parseRequest(std::string_view text) {
  if (text.empty() || text.size() > kMaxMessage) return std::nullopt;
  const std::size_t a = text.find(';');
  if (a == std::string_view::npos) return std::nullopt;
  const std::size_t b = text.find(';', a + 1);
  if (b == std::string_view::npos) return std::nullopt;
  const auto robot = parseField(text.substr(0, a));
  const auto slot = parseField(text.substr(a + 1, b - a - 1));
  if (!robot || !slot) return std::nullopt;
  Request r{*robot, *slot, std::string(text.substr(b + 1))};
  if (r.command.empty() || !printable(r.command)) return std::nullopt;
  return r;
}

std::string formatReply(const Reply& r) {
  const char* prefix = r.kind == ReplyKind::Ok ? "QoK" : r.kind == ReplyKind::OkErrorActive ? "Qok" : "QeR";
  std::string s = prefix + r.answer;
  if (s.size() > kMaxMessage) s.resize(kMaxMessage);
  return s;
}

std::optional<Reply> parseReply(std::string_view text) {
  if (text.size() < 3 || text.size() > kMaxMessage) return std::nullopt;
  const std::string_view prefix = text.substr(0, 3);
  Reply r;
  if (prefix == "QoK")
    r.kind = ReplyKind::Ok;
  else if (prefix == "Qok")
    r.kind = ReplyKind::OkErrorActive;
  else if (prefix == "QeR")
    r.kind = ReplyKind::Error;
  else
    return std::nullopt;
  r.answer = std::string(text.substr(3));
  if (!printable(r.answer)) return std::nullopt;
  return r;
}

std::optional<std::string_view> argumentsOf(std::string_view command, std::string_view word) {
  if (command.size() < word.size() || command.substr(0, word.size()) != word) return std::nullopt;
  return command.substr(word.size());
}

}  // namespace aramis::hal::r3
