// PointMorph Core: error reporting without exceptions crossing the library boundary.
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <utility>

namespace pointmorph
{

/// Result of a Core call: ok, or an error message that names what is wrong and how to fix it.
/// The VTK filter prints the message with vtkErrorMacro; Core itself never aborts.
struct Status
{
  enum class Code
  {
    Ok,
    InvalidInput,
    NumericalFailure,
    Cancelled
  };
  Code code = Code::Ok;
  std::string message;

  static Status success() { return {}; }
  static Status invalid(std::string m) { return { Code::InvalidInput, std::move(m) }; }
  static Status numerical(std::string m) { return { Code::NumericalFailure, std::move(m) }; }
  static Status cancelled() { return { Code::Cancelled, "cancelled by the user" }; }
  bool ok() const { return code == Code::Ok; }
  explicit operator bool() const { return ok(); }
};

/// Progress callback: fraction in [0,1] of the current stage and a short stage name.
/// Return false to cancel; the call then stops at the next check and returns a Status saying so.
using ProgressCallback = std::function<bool(double fraction, const char* stage)>;

/// Report progress (the fraction clamped to [0, 1]); false where the callback asks to cancel.
inline bool report(const ProgressCallback& cb, double fraction, const char* stage)
{
  return !cb || cb(std::min(1.0, std::max(0.0, fraction)), stage);
}

} // namespace pointmorph
