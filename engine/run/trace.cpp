#include "engine/run/trace.h"

namespace formica {

std::string format_trace_record(const TraceRecord& r) {
  std::string line = std::to_string(r.wave);
  line += '\t';
  line += std::to_string(r.at.t);
  line += '\t';
  line += std::to_string(r.at.microstep);
  line += '\t';
  line += r.instance;
  line += '\t';
  line += r.block;
  line += '.';
  line += r.port;
  line += '\t';
  line += r.value.str();
  line += '\n';
  return line;
}

TextTrace::TextTrace(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {}

TextTrace::~TextTrace() {
  if (file_) std::fclose(file_);
}

void TextTrace::record(const TraceRecord& r) {
  if (!file_) return;
  std::string line = format_trace_record(r);
  std::fwrite(line.data(), 1, line.size(), file_);
  ++records_;
}

void StringTrace::record(const TraceRecord& r) {
  text_ += format_trace_record(r);
}

uint64_t StringTrace::hash() const {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text_) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace formica
