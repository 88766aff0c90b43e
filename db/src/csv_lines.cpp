#include "csv_lines.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <system_error>

#include "rig/db/csv_import.h"

namespace rig::db {
namespace {

// The longest line: about 10 000 readings a fill, and the same pages again every time.
constexpr std::size_t kBufferBytes = kMaxCsvLineBytes;

std::string too_long() {
  return "is more than " + std::to_string(kMaxCsvBytes >> 20) +
         " MiB, more than an import reads (10^6 readings are about 100 MB)";
}

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::filesystem::path& file) : name_(file.string()) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
      throw InputError(name_, 0, 0, "is a directory, not a CSV file");
    in_.open(file, std::ios::binary);
    if (!in_) throw InputError(name_, 0, 0, "cannot open file");
    regular_ = std::filesystem::is_regular_file(file, ec);
    const auto size = std::filesystem::file_size(file, ec);  // a pipe has none
    if (!ec && size > kMaxCsvBytes) throw InputError(name_, 0, 0, too_long());
  }
  bool reopens() const override { return regular_; }
  std::size_t read(char* out, std::size_t size) override {
    in_.read(out, static_cast<std::streamsize>(size));
    if (in_.bad()) throw InputError(name_, 0, 0, "cannot read file");
    return static_cast<std::size_t>(in_.gcount());
  }

 private:
  std::string name_;
  std::ifstream in_;
  bool regular_ = false;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : rest_(bytes) {}
  std::size_t read(char* out, std::size_t size) override {
    const std::size_t n = std::min(size, rest_.size());
    std::memcpy(out, rest_.data(), n);
    rest_.remove_prefix(n);
    return n;
  }
  bool reopens() const override { return true; }

 private:
  std::string_view rest_;
};

}  // namespace

OpenSource file_source(const std::filesystem::path& file) {
  auto first = std::make_shared<std::unique_ptr<ByteSource>>(std::make_unique<FileSource>(file));
  // The first open is made here, so that a missing file is refused before anything else.
  return [file, first]() -> std::unique_ptr<ByteSource> {
    if (*first) return std::move(*first);
    return std::make_unique<FileSource>(file);
  };
}

OpenSource memory_source(std::string_view bytes) {
  return [bytes] { return std::make_unique<MemorySource>(bytes); };
}

LineReader::LineReader(std::unique_ptr<ByteSource> source, std::string name, Sha256* digest)
    : source_(std::move(source)), name_(std::move(name)), digest_(digest), buffer_(kBufferBytes) {}

bool LineReader::fill() {
  if (at_end_) return false;
  std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
  end_ -= begin_;
  begin_ = 0;
  if (end_ == buffer_.size())  // one line fills the buffer
    throw InputError(name_, number_ + 1, 0,
                     "the line is more than " + std::to_string(kMaxCsvLineBytes >> 20) +
                         " MiB long, more than any row of readings");
  std::size_t got = 0;
  do {  // the first fill holds at least the 3 bytes of a BOM, unless the file is shorter
    const std::size_t n = source_->read(buffer_.data() + end_, buffer_.size() - end_);
    if (n == 0) break;
    total_ += n;
    if (total_ > kMaxCsvBytes) throw InputError(name_, 0, 0, too_long());
    if (digest_) digest_->update(std::string_view(buffer_.data() + end_, n));
    end_ += n;
    got += n;
  } while (first_ && end_ < 3);
  if (first_) {
    first_ = false;
    constexpr std::string_view kBom = "\xEF\xBB\xBF";
    if (std::string_view(buffer_.data(), end_).substr(0, 3) == kBom) begin_ = 3;
  }
  if (got == 0) at_end_ = true;
  return got > 0;
}

bool LineReader::next(std::string_view* line) {
  std::size_t searched = begin_;
  while (true) {
    const void* found = std::memchr(buffer_.data() + searched, '\n', end_ - searched);
    if (found) {
      const auto at = static_cast<std::size_t>(static_cast<const char*>(found) - buffer_.data());
      *line = std::string_view(buffer_.data() + begin_, at - begin_);
      begin_ = at + 1;
      terminated_ = true;
      ++number_;
      return true;
    }
    const std::size_t kept = end_ - begin_;
    if (!fill()) {
      if (end_ == begin_) return false;
      *line = std::string_view(buffer_.data() + begin_, end_ - begin_);
      begin_ = end_;
      terminated_ = false;
      ++number_;
      return true;
    }
    searched = begin_ + kept;
  }
}

}  // namespace rig::db
