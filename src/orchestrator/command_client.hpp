#pragma once
// One command to ius-control's Unix command socket: connect, send the line, read the reply
// line. Unlike runtime::sendCommand this is bounded by a timeout, so a controller that stopped
// answering fails the session instead of hanging it.
#include <string>

namespace ius::orchestrator {

// Returns the reply without its newline (e.g. "ok hold 1" or "error ..."). Throws
// OrchestratorError naming the socket path on connect, send or receive failure or timeout.
std::string sendCommandLine(const std::string& socket_path, const std::string& line,
                            double timeout_s = 10.0);

}  // namespace ius::orchestrator
