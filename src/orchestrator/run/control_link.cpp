#include "orchestrator/run/control_link.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "orchestrator/command_client.hpp"

namespace ius::orchestrator {

StatusLine::StatusLine(const std::string& reply) : raw_(reply) {
  std::istringstream words(reply);
  std::string word;
  while (words >> word) {
    const auto eq = word.find('=');
    if (eq != std::string::npos) fields_[word.substr(0, eq)] = word.substr(eq + 1);
  }
}

std::string StatusLine::text(const std::string& key) const {
  const auto it = fields_.find(key);
  return it == fields_.end() ? std::string() : it->second;
}

double StatusLine::number(const std::string& key) const {
  const auto it = fields_.find(key);
  if (it == fields_.end()) return NAN;
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  return end == it->second.c_str() ? NAN : value;
}

ControlLink::ControlLink(SimGate& gate, std::string socket_path, double period_s)
    : gate_(gate), socket_(std::move(socket_path)), period_s_(period_s) {}

std::string ControlLink::command(const std::string& line) {
  const std::string reply = gate_.command(socket_, line, period_s_);
  if (reply.rfind("ok", 0) != 0) {
    throw ControlRefused("ius-control refused `" + line + "`: " + reply);
  }
  return reply;
}

StatusLine ControlLink::status() const {
  return StatusLine(sendCommandLine(socket_, "status", 5.0));
}

bool ControlLink::idle(const StatusLine& status) {
  return status.number("setpoints") == 0.0;
}

void ControlLink::runUntil(const std::string& what,
                           const std::function<bool(const StatusLine&)>& done, double step_s,
                           double timeout_s, const std::function<void()>& each_step) {
  const double until = gate_.simTime() + timeout_s;
  while (true) {
    const StatusLine s = status();
    const std::string state = s.text("state");
    if (!state.empty() && state != "normal") {
      throw ControlRefused(what + ": ius-control is in state " + state +
                           " (safety=" + s.text("safety") + ")");
    }
    if (done(s)) return;
    if (gate_.simTime() >= until) {
      throw ControlRefused(what + ": not done after " + std::to_string(timeout_s) +
                           " s of simulated time (" + s.raw() + ")");
    }
    gate_.runFor(step_s);
    if (each_step) each_step();
  }
}

}  // namespace ius::orchestrator
