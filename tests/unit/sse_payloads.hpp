#pragma once
// For the web view's tests: the "data:" payloads of the server-sent-event messages named `event`
// in a concatenation of messages (what a client queue hands to one page).
#include <string>
#include <vector>

inline std::vector<std::string> sse_payloads(const std::string& stream, const std::string& event) {
  std::vector<std::string> out;
  const std::string head = "event: " + event + "\ndata: ";
  for (std::size_t p = stream.find(head); p != std::string::npos; p = stream.find(head, p + 1)) {
    const std::size_t b = p + head.size();
    out.push_back(stream.substr(b, stream.find('\n', b) - b));
  }
  return out;
}
