// Tracing: a compact record per firing output (wave, time, instance, block, port, value).
// Switched on per runtime; when off, the only cost is one predictable branch per output.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "engine/core/time.h"
#include "engine/core/value.h"

namespace formica {

struct TraceRecord {
  uint64_t wave;
  Instant at;
  const std::string& instance;
  const std::string& block;
  const std::string& port;
  const Value& value;
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void record(const TraceRecord& r) = 0;
};

/// One tab-separated line per record: wave, t (ns), microstep, instance, block.port, value.
class TextTrace : public TraceSink {
 public:
  /// Writes to a file (nullptr on failure: check ok()).
  explicit TextTrace(const std::string& path);
  ~TextTrace() override;
  TextTrace(const TextTrace&) = delete;
  TextTrace& operator=(const TextTrace&) = delete;
  bool ok() const { return file_ != nullptr; }
  void record(const TraceRecord& r) override;
  uint64_t records() const { return records_; }

 private:
  std::FILE* file_ = nullptr;
  uint64_t records_ = 0;
};

/// Keeps the trace in memory (tests, hashing).
class StringTrace : public TraceSink {
 public:
  void record(const TraceRecord& r) override;
  const std::string& text() const { return text_; }
  uint64_t hash() const;  // FNV-1a of the text

 private:
  std::string text_;
};

std::string format_trace_record(const TraceRecord& r);

}  // namespace formica
