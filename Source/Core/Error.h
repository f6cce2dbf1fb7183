#pragma once
// Errors carry their context (file, JSON path, pass name, shader file:line) in the message;
// the runner turns any Exception into one clear line and a non-zero exit.
#include <sstream>
#include <stdexcept>
#include <string>

namespace viscache {

class Exception : public std::runtime_error {
public:
    explicit Exception(const std::string& message) : std::runtime_error(message) {}
};

namespace detail {
inline void appendAll(std::ostringstream&) {}
template <typename T, typename... Rest>
void appendAll(std::ostringstream& os, const T& first, const Rest&... rest) {
    os << first;
    appendAll(os, rest...);
}
} // namespace detail

/// Concatenates all arguments with operator<< into one string.
template <typename... Args>
std::string concat(const Args&... args) {
    std::ostringstream os;
    detail::appendAll(os, args...);
    return os.str();
}

/// Throws viscache::Exception with the concatenation of the arguments.
template <typename... Args>
[[noreturn]] void throwError(const Args&... args) {
    throw Exception(concat(args...));
}

} // namespace viscache
