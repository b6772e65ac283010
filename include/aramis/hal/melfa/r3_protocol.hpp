#pragma once
// The MELFA data-link text protocol "R3" over TCP (docs/protocols/melfa.md): a request is
// `<robot>;<slot>;<COMMAND><args>` of at most 255 bytes with no terminator; the
// reply is `QoK<answer>`, `Qok<answer>` (a controller error is active) or
// `QeR<error number>`. Requests and replies alternate strictly, so one message is
// what one side wrote before waiting for the other (docs/protocols/melfa.md).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace aramis::hal::r3 {

inline constexpr std::size_t kMaxMessage = 255;

struct Request {
  int robot = 1;
  int slot = 1;
  std::string command;  // the command word and its arguments, e.g. "RUNMXTJ;1", "OVRD=50"
};

// Throws std::invalid_argument when the request would exceed kMaxMessage bytes or
// the command contains bytes a controller cannot take (control characters but the
// EMDAT line separator 0x0B).
std::string formatRequest(const Request& request);
std::optional<Request> parseRequest(std::string_view text);

enum class ReplyKind { Ok, OkErrorActive, Error };

struct Reply {
  ReplyKind kind = ReplyKind::Ok;
  std::string answer;  // after the three-letter prefix (the error number for QeR)
  bool ok() const { return kind != ReplyKind::Error; }
};

std::string formatReply(const Reply& reply);  // truncated to kMaxMessage
std::optional<Reply> parseReply(std::string_view text);

// Whether `command` starts with the command word `word` (e.g. "RUN" for "RUNMXTJ;1"): the argument text
// after the word, else nullopt.
std::optional<std::string_view> argumentsOf(std::string_view command, std::string_view word);

// Program lines travel in one EMDAT request separated by this byte (*assumed*, docs/protocols/melfa.md).
inline constexpr char kLineSeparator = '\x0b';

}  // namespace aramis::hal::r3
