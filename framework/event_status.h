// EventStatus: what an event handler (discrete update, witness handler,
// publish, initialization event) reports to the simulator.
//
//   did nothing           the handler had nothing to do
//   succeeded             it did its work
//   reached termination   the run should end: the simulator finishes the
//                         events of this instant, then AdvanceTo returns at
//                         this time with the message in its result
//   failed                the run cannot go on: AdvanceTo throws a
//                         blockwork::Error naming the block and the message
//
// Handlers declared with a void return type report "succeeded".
#pragma once

#include <string>
#include <utility>

namespace blockwork {

/// What an event handler reports (see the file comment).
class EventStatus {
 public:
  /// In increasing severity: the simulator acts on the most severe status
  /// of an instant.
  enum class Severity { kDidNothing = 0, kSucceeded = 1, kReachedTermination = 2, kFailed = 3 };

  /// The handler had nothing to do.
  static EventStatus DidNothing() { return EventStatus(Severity::kDidNothing, {}); }
  /// The handler did its work.
  static EventStatus Succeeded() { return EventStatus(Severity::kSucceeded, {}); }
  /// The run should end at this instant; `message` says why.
  static EventStatus ReachedTermination(std::string message) {
    return EventStatus(Severity::kReachedTermination, std::move(message));
  }
  /// The run cannot go on; `message` says why.
  static EventStatus Failed(std::string message) { return EventStatus(Severity::kFailed, std::move(message)); }

  /// How severe the status is.
  Severity severity() const { return severity_; }
  /// Why (empty for did nothing and succeeded).
  const std::string& message() const { return message_; }
  /// Whether the severity is kDidNothing.
  bool did_nothing() const { return severity_ == Severity::kDidNothing; }
  /// Whether the severity is kSucceeded.
  bool succeeded() const { return severity_ == Severity::kSucceeded; }
  /// Whether the severity is kReachedTermination.
  bool reached_termination() const { return severity_ == Severity::kReachedTermination; }
  /// Whether the severity is kFailed.
  bool failed() const { return severity_ == Severity::kFailed; }

 private:
  EventStatus(Severity severity, std::string message) : severity_(severity), message_(std::move(message)) {}
  Severity severity_;
  std::string message_;
};

/// "did nothing", "succeeded", "reached termination", "failed".
inline const char* to_string(EventStatus::Severity severity) {
  switch (severity) {
    case EventStatus::Severity::kDidNothing: return "did nothing";
    case EventStatus::Severity::kSucceeded: return "succeeded";
    case EventStatus::Severity::kReachedTermination: return "reached termination";
    case EventStatus::Severity::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace blockwork
