// The JSON Lines stream: lines judged by several threads, written in input
// order, with bounded memory and unique ids (docs/reliability.md).
#include "concur/io.hpp"
#include "concur/certificate.hpp"

#include "concur/float_reference.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <istream>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "grasp_access.hpp"
#include "io_detail.hpp"

namespace concur {

std::string judge_line(std::string_view line, const read_options& options, bool& failed) {
  judge_options o;
  o.read = options;
  return judge_line(line, o, failed);
}

namespace {

/// judge_line appended to `out` (no newline), also giving the id's compact
/// JSON text ("" when unreadable); returns whether it is an error line.
/// The error line of a line too long to read (judge_options::max_line_bytes).
void overlong_line(std::size_t bytes, const judge_options& options, std::string& out) {
  out.append("{\"id\":null,\"error\":\"line of ")
      .append(std::to_string(bytes))
      .append(" bytes, longer than the limit of ")
      .append(std::to_string(options.max_line_bytes))
      .append(" bytes: not read\"}");
}

/// Lines over this size are parsed one at a time (their JSON tree takes
/// about 40 times their size): peak memory does not grow with the threads.
constexpr std::size_t big_line = 64u << 10;
std::mutex big_line_mutex;

bool judge_line_into(std::string_view line, const judge_options& options, std::string* id_text, std::string& out) {
  const std::size_t start = out.size();
  std::string id = "null";  // the id's JSON text, echoed
  if (id_text) id_text->clear();
  if (line.size() > options.max_line_bytes) {
    overlong_line(line.size(), options, out);
    return true;
  }
  std::unique_lock<std::mutex> big(big_line_mutex, std::defer_lock);
  if (line.size() > big_line) big.lock();
  try {
    // One grasp per thread, refilled line after line: its rationals keep
    // their limbs, so reading a usual line makes no GMP allocation.
    thread_local grasp g = detail::grasp_access::blank();
    detail::read_grasp(line, options.read, g, id);
    if (id_text && id != "null") *id_text = id;
    if (options.profile) {
      const std::string fields = profile_json(g, options.digits);
      out.append("{\"id\":").append(id).append(",").append(fields, 1, std::string::npos);
      return false;
    }
    const judge_result r = options.engine == engine::exact
                               ? judge(g, options.settings)
                               : as_judgment(float_reference::judge(to_doubles(g), options.float_options));
    if (options.critical_mu || options.certificate) {
      // Extra objects after the judgment; one that fails gives its own
      // {"error": ...} object, the judgment stands, and the line counts as
      // failed (exit status 1).
      bool extra_failed = false;
      auto extra = [&](const char* name, auto&& compute) {
        std::string text;
        try {
          text = compute();
        } catch (const std::exception& e) {
          text.clear();
          detail::append_error(text, "null", std::string(name) + ": " + e.what());
          text.erase(1, 10);  // {"id":null,"error":...} -> {"error":...}
          extra_failed = true;
        }
        out.pop_back();  // the closing brace
        out.append(",\"").append(name).append("\":").append(text).push_back('}');
      };
      detail::append_judgment(out, id, r);
      if (options.critical_mu) extra("critical_mu", [&] { return critical_mu_json(g, options.digits); });
      if (options.certificate)
        extra("certificate", [&] { return certificate_json(certify_force_closure(g, r)); });
      return extra_failed;
    }
    detail::append_judgment(out, id, r);
    return false;
  } catch (const std::exception& e) {
    // Bad input is std::invalid_argument; anything else (e.g. bad_alloc on a
    // huge exact number) still yields an error line: nothing is dropped.
    if (id_text && id != "null") *id_text = id;  // a bad record's id still counts for uniqueness
    out.resize(start);
    detail::append_error(out, id,
                         dynamic_cast<const std::invalid_argument*>(&e) ? std::string(e.what())
                                                                        : std::string("internal error: ") + e.what());
    return true;
  }
}

/// The ids seen so far in a stream, each with the line it was first seen on:
/// entries (line, length, bytes) packed in 1 MiB chunks (no reallocation
/// peaks) and an open-addressing table of 32-bit entry offsets, about
/// (length + 10) bytes per distinct id.
class id_registry {
 public:
  /// Registers `id` for `line`; returns the line it was first seen on when it
  /// is a repeat.  Exact: ids are compared byte by byte, never by hash alone.
  std::optional<std::size_t> insert(std::string_view id, std::size_t line) {
    if (full_) return std::nullopt;
    if (4 * (count_ + 1) > 3 * slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t h = hash(id) & mask;; h = (h + 1) & mask) {
      if (slots_[h] == 0) {
        const std::size_t need = id.size() + 20;
        if (need > chunk_size) return std::nullopt;  // an id over 1 MiB is not remembered
        if (chunks_.empty() || used_ + need > chunk_size) {
          if ((chunks_.size() + 1) * chunk_size >= 0xffffffffu) {
            full_ = true;  // 4 GiB of ids: stop checking
            return std::nullopt;
          }
          chunks_.emplace_back(new char[chunk_size]);
          used_ = 0;
        }
        const std::size_t at = (chunks_.size() - 1) * chunk_size + used_;
        char* p = chunks_.back().get() + used_;
        p = put(p, line);
        p = put(p, id.size());
        std::copy(id.begin(), id.end(), p);
        used_ = static_cast<std::size_t>(p + id.size() - chunks_.back().get());
        slots_[h] = static_cast<std::uint32_t>(at + 1);
        ++count_;
        return std::nullopt;
      }
      const entry e = read(slots_[h]);
      if (e.id == id) return e.line;
    }
  }

 private:
  static constexpr std::size_t chunk_size = 1u << 20;
  struct entry {
    std::size_t line;
    std::string_view id;
  };
  static std::size_t hash(std::string_view s) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  static char* put(char* p, std::size_t v) {  // LEB128
    do {
      const unsigned char byte = static_cast<unsigned char>(v & 0x7f);
      v >>= 7;
      *p++ = static_cast<char>(byte | (v ? 0x80 : 0));
    } while (v);
    return p;
  }
  static const char* get(const char* p, std::size_t& v) {
    v = 0;
    for (int shift = 0;; shift += 7) {
      const unsigned char byte = static_cast<unsigned char>(*p++);
      v |= static_cast<std::size_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return p;
    }
  }
  entry read(std::uint32_t slot) const {
    const std::size_t at = slot - 1;
    const char* p = chunks_[at / chunk_size].get() + at % chunk_size;
    entry e{};
    std::size_t length = 0;
    p = get(get(p, e.line), length);
    e.id = std::string_view(p, length);
    return e;
  }
  void grow() {
    std::vector<std::uint32_t> old(std::max<std::size_t>(1024, 2 * slots_.size()), 0);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const std::uint32_t slot : old) {
      if (slot == 0) continue;
      std::size_t h = hash(read(slot).id) & mask;
      while (slots_[h] != 0) h = (h + 1) & mask;
      slots_[h] = slot;
    }
  }
  std::vector<std::unique_ptr<char[]>> chunks_;
  std::size_t used_ = 0;  // bytes used in the last chunk
  std::vector<std::uint32_t> slots_;
  std::size_t count_ = 0;
  bool full_ = false;
};

}  // namespace

std::string judge_line(std::string_view line, const judge_options& options, bool& failed) {
  std::string out;
  out.reserve(1536);
  failed = judge_line_into(line, options, nullptr, out);
  return out;
}

std::size_t judge_stream(std::istream& in, std::ostream& out, const read_options& options) {
  judge_options o;
  o.read = options;
  return judge_stream(in, out, o);
}

namespace {
std::size_t stream(std::istream& in, std::ostream& out, const judge_options& options, std::vector<std::string>* ids);
}  // namespace

std::size_t judge_stream(std::istream& in, std::ostream& out, const judge_options& options) {
  return stream(in, out, options, nullptr);
}

std::size_t judge_block(std::istream& in, std::ostream& out, const judge_options& options,
                        std::vector<std::string>& ids) {
  judge_options o = options;
  o.unique_ids = false;  // the caller's, over the whole stream
  return stream(in, out, o, &ids);
}

namespace {

/// judge_stream, and with `ids` judge_block: each line's id collected in
/// input order (by the writing thread).
std::size_t stream(std::istream& in, std::ostream& out, const judge_options& options, std::vector<std::string>* ids) {
  // Every thread (the caller and threads - 1 more) takes the next block of
  // the input (whole lines, about `block` bytes), splits and judges it into a
  // buffer of its own and commits it; committed chunks are written in input
  // order by one thread at a time, whichever commits the one next in line,
  // outside the lock.  Under the locks a thread only copies bytes or moves
  // pointers, so the threads seldom wait for each other, and a line's text
  // stays in the cache of the core that judged it.  At most `window` chunks
  // are read ahead of the one written next: memory is bounded whatever one
  // slow line does.
  const unsigned threads = std::max(1u, options.threads);
  constexpr std::size_t block = 32u << 10;
  const std::size_t window = 8 * static_cast<std::size_t>(threads);
  struct alignas(64) chunk_buffer {  // in cache lines of its own
    std::string input;  // whole lines, each ending in '\n' but perhaps the input's last
    std::vector<std::pair<std::size_t, std::size_t>> lines;  // line j's [begin, end) in input, without '\r\n'
    std::string text;                    // their output lines, each ending in '\n'
    std::vector<std::size_t> ends;       // line j's end in text
    std::vector<std::string> ids;        // line j's id text, for the uniqueness check
    std::vector<char> failed;
    // Lines longer than max_line_bytes, not kept: each is an empty line at
    // this offset of `input` standing for its length in bytes.
    std::vector<std::pair<std::size_t, std::size_t>> overlong;
    std::uint64_t ticket = 0;  // its place in the input
    double end_bytes = 0;      // input bytes read up to its end (progress)
    unsigned owner = 0;        // the thread that last filled it
  };

  std::mutex in_mutex;  // the input and everything up to `mutex`
  bool more = true;
  std::string carry;  // the start of a line the last block cut
  std::exception_ptr read_error;
  std::uint64_t next_ticket = 0;
  double read_bytes = 0;
  std::mutex mutex;  // everything below
  std::condition_variable room;  // the window has moved
  std::uint64_t next_write = 0;
  bool writing = false;  // a thread is writing chunks (then it alone touches `seen` and the counts)
  std::vector<chunk_buffer*> ready(window, nullptr);  // committed, by ticket % window
  constexpr std::size_t ahead_bytes = 32u << 20;
  std::size_t buffered = 0;  // input bytes of the blocks read and not yet written
  std::vector<std::unique_ptr<chunk_buffer>> buffers;
  std::vector<chunk_buffer*> spare;
  id_registry seen;
  std::size_t written = 0, failures = 0;
  std::exception_ptr error;
  bool stop = false;

  const auto start = std::chrono::steady_clock::now();
  auto last_report = start;
  // The input's size, when it can be known (a file), for the progress ETA.
  double total_bytes = 0;
  if (options.progress) {
    const auto here = in.tellg();
    if (here != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
      total_bytes = static_cast<double>(in.tellg() - here);
      in.seekg(here);
    }
    in.clear();
  }

  // Under `mutex`: a spare buffer, preferably one this thread filled last.
  auto take = [&](unsigned me) {
    for (std::size_t k = spare.size(); k-- > 0;)
      if (spare[k]->owner == me) {
        chunk_buffer* b = spare[k];
        spare.erase(spare.begin() + static_cast<std::ptrdiff_t>(k));
        return b;
      }
    if (!spare.empty()) {
      chunk_buffer* b = spare.back();
      spare.pop_back();
      return b;
    }
    buffers.push_back(std::make_unique<chunk_buffer>());
    return buffers.back().get();
  };
  // Under `in_mutex`: up to `cap` bytes into `to`, as many as can be read
  // without waiting; when none can, waits for some unless `wait` is false
  // (then returns -1).  0 at the end of the input.
  auto read_ready = [&](char* to, std::size_t cap, bool wait) -> std::streamsize {
    std::streambuf* sb = in.rdbuf();
    std::streamsize ready = sb ? sb->in_avail() : -1;  // -1: the end; 0: unknown (a pipe with nothing in it)
    if (ready == 0) {
      if (!wait) return -1;
      ready = sb->sgetc() == std::streambuf::traits_type::eof() ? -1 : sb->in_avail();  // waits for input
    }
    return ready <= 0 ? 0 : sb->sgetn(to, std::min<std::streamsize>(ready, static_cast<std::streamsize>(cap)));
  };
  // Under `in_mutex`: b.input is the start of a line longer than the limit;
  // reads on to its end without keeping it, and leaves in b.input an empty
  // line standing for it (b.overlong) and whole lines read after it.
  auto skip_overlong = [&](chunk_buffer& b) {
    std::size_t length = b.input.size();
    bool cr = !b.input.empty() && b.input.back() == '\r';  // the last byte read is a CR
    std::string().swap(b.input);
    std::vector<char> piece(block);
    for (;;) {
      std::streamsize n = 0;
      try {
        n = read_ready(piece.data(), block, true);
      } catch (const std::exception& e) {
        in.setstate(std::ios::badbit);
        read_error = std::make_exception_ptr(std::runtime_error(std::string("error reading the input: ") + e.what()));
        more = false;
        return;  // the long line is lost with the failing block, as any line of it
      }
      if (n <= 0) {  // the input ends with the long line
        more = false;
        in.setstate(std::ios::eofbit);
        b.overlong.emplace_back(0, length);
        b.input.assign(1, '\n');
        return;
      }
      const void* nl = std::memchr(piece.data(), '\n', static_cast<std::size_t>(n));
      if (!nl) {
        length += static_cast<std::size_t>(n);
        cr = piece[static_cast<std::size_t>(n) - 1] == '\r';
        continue;
      }
      const std::size_t at = static_cast<std::size_t>(static_cast<const char*>(nl) - piece.data());
      length += at;
      if (at > 0 ? piece[at - 1] == '\r' : cr) --length;  // a CR before the LF is not the line's, as in splitting
      b.overlong.emplace_back(0, length);
      b.input.assign(1, '\n');
      // What follows it in this piece: whole lines kept, a cut line carried.
      const std::string_view rest(piece.data() + at + 1, static_cast<std::size_t>(n) - at - 1);
      const std::size_t last = rest.rfind('\n');
      if (last != std::string_view::npos) b.input.append(rest.substr(0, last + 1));
      carry.assign(rest.substr(last == std::string_view::npos ? 0 : last + 1));
      return;
    }
  };
  // Under `in_mutex`: fills b->input with the next whole lines, about `block`
  // bytes (more when one line is longer); empty at the end of the input.
  auto read_block = [&](chunk_buffer& b) {
    b.input.swap(carry);  // the cut line's start first (it holds no '\n')
    carry.clear();
    b.overlong.clear();
    bool whole_line = false;  // b.input holds a '\n'
    while (more) {
      // A chunk of `block` bytes, in pieces of what can be read without
      // waiting; it ends early when nothing more can be read without waiting
      // and a whole line is here, so that its answer need not wait.
      const std::size_t old = b.input.size();
      b.input.resize(old + block);
      std::size_t got = 0;
      bool end = false;
      try {
        while (got < block) {
          // With a whole line here, do not wait: answer the lines there are
          // (the '\n' is in this chunk).
          const std::streamsize n = read_ready(&b.input[old + got], block - got, !whole_line);
          if (n < 0) break;
          if (n == 0) {
            end = true;
            break;
          }
          whole_line = whole_line || std::memchr(&b.input[old + got], '\n', static_cast<std::size_t>(n)) != nullptr;
          got += static_cast<std::size_t>(n);
        }
      } catch (const std::exception& e) {
        // The stream ends here: the lines before this block are still judged
        // and written, then judge_stream throws this.  The block is dropped
        // (what of it was read is not returned, and its start is a cut line).
        in.setstate(std::ios::badbit);
        read_error = std::make_exception_ptr(std::runtime_error(std::string("error reading the input: ") + e.what()));
        more = false;
        b.input.clear();
        break;
      }
      b.input.resize(old + got);
      // Earlier chunks of this block held no '\n' (else it would have ended):
      // b.input is one line so far.  Beyond the limit it is not kept.
      if (!whole_line && b.input.size() > options.max_line_bytes) {
        skip_overlong(b);
        break;
      }
      if (end) {
        more = false;
        in.setstate(std::ios::eofbit);
        break;
      }
      const void* nl = memrchr(b.input.data() + old, '\n', got);
      if (nl) {
        const std::size_t cut = static_cast<std::size_t>(static_cast<const char*>(nl) - b.input.data()) + 1;
        carry.assign(b.input, cut, std::string::npos);
        b.input.resize(cut);
        break;
      }
    }
    read_bytes += static_cast<double>(b.input.size());
    b.end_bytes = read_bytes;
  };
  // Writes chunk b (the next in order); only the thread that is `writing`.
  auto write = [&](const chunk_buffer& b) {
    const std::size_t lines = b.ends.size();
    std::size_t run = 0;  // start of the text not written yet
    for (std::size_t j = 0; j < lines; ++j) {
      ++written;
      failures += static_cast<std::size_t>(b.failed[j]);
      const std::string& id = b.ids[j];
      if (ids) ids->push_back(id);
      if (!options.unique_ids || id.empty()) continue;
      const auto first = seen.insert(id, written);
      if (!first) continue;
      // In input order, so "first" is the same whatever the threads do.
      // The line's text is replaced by an error line echoing the id exactly.
      const std::size_t from = j == 0 ? 0 : b.ends[j - 1];
      out.write(b.text.data() + run, static_cast<std::streamsize>(from - run));
      run = b.ends[j];
      std::string error;
      detail::append_error(error, id,
                           "id: " + id + " repeats the id of line " + std::to_string(*first) + " (ids must be unique in a stream)");
      out << error << '\n';
      failures += 1 - static_cast<std::size_t>(b.failed[j]);  // an error line either way
    }
    out.write(b.text.data() + run, static_cast<std::streamsize>(b.ends[lines - 1] - run));
    if (options.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report > std::chrono::milliseconds(500)) {
        last_report = now;
        const double secs = std::chrono::duration<double>(now - start).count();
        std::fprintf(stderr, "\rconcur: %zu lines, %.0f lines/s", written,
                     secs > 0 ? static_cast<double>(written) / secs : 0.0);
        // ETA from the share of the input's bytes written so far.
        const double share = total_bytes > 0 ? std::min(1.0, b.end_bytes / total_bytes) : 0;
        if (share > 0) std::fprintf(stderr, ", %.0f%%, ETA %.0f s  ", 100 * share, secs * (1 - share) / share);
        std::fflush(stderr);
      }
    }
  };

  auto run = [&](unsigned me) {
    std::vector<chunk_buffer*> batch;  // chunks this thread writes in one go
    try {
      for (;;) {
        chunk_buffer* b = nullptr;
        {
          std::lock_guard<std::mutex> input_lock(in_mutex);
          {
            std::unique_lock<std::mutex> lock(mutex);
            // Read ahead at most `window` blocks and, beyond the next one to
            // write, at most `ahead_bytes` of input (long lines make big blocks).
            room.wait(lock, [&] {
              return stop || (next_ticket < next_write + window && (buffered < ahead_bytes || next_ticket == next_write));
            });
            if (stop || !more) return;
            b = take(me);
          }
          b->owner = me;
          // After a huge line, give its memory back rather than keep it.
          constexpr std::size_t keep = 16u << 20;
          if (b->input.capacity() > keep) std::string().swap(b->input);
          if (carry.capacity() > keep && carry.size() < block) std::string(carry).swap(carry);
          read_block(*b);
          b->ticket = next_ticket;
          if (!b->input.empty()) ++next_ticket;
          std::lock_guard<std::mutex> lock(mutex);
          buffered += b->input.size();
        }
        if (b->input.empty()) {  // the input ended exactly at a block's start
          std::lock_guard<std::mutex> lock(mutex);
          spare.push_back(b);
          return;
        }
        // Its lines, as std::getline reads them (a last line without '\n' too).
        b->lines.clear();
        for (std::size_t from = 0; from < b->input.size();) {
          const void* nl = std::memchr(b->input.data() + from, '\n', b->input.size() - from);
          const std::size_t to = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - b->input.data())
                                    : b->input.size();
          b->lines.emplace_back(from, detail::line_end(b->input, from, to));
          from = to + 1;
        }
        const std::size_t lines = b->lines.size();
        b->text.clear();
        if (b->text.capacity() == 0) b->text.reserve(3 * block);  // a typical chunk's output
        b->ends.resize(lines);
        b->ids.resize(lines);
        b->failed.resize(lines);
        std::size_t next_overlong = 0;
        for (std::size_t j = 0; j < lines; ++j) {
          const auto [from, to] = b->lines[j];
          if (next_overlong < b->overlong.size() && b->overlong[next_overlong].first == from) {
            overlong_line(b->overlong[next_overlong++].second, options, b->text);
            b->ids[j].clear();
            b->failed[j] = true;
          } else {
            b->failed[j] = judge_line_into(std::string_view(b->input.data() + from, to - from), options,
                                           options.unique_ids || ids ? &b->ids[j] : nullptr, b->text);
          }
          b->text += '\n';
          b->ends[j] = b->text.size();
        }
        std::unique_lock<std::mutex> lock(mutex);
        ready[b->ticket % window] = b;
        if (writing) continue;  // the writing thread takes it
        writing = true;
        for (;;) {
          batch.clear();
          for (chunk_buffer* c; (c = ready[(next_write + batch.size()) % window]) != nullptr &&
                                c->ticket == next_write + batch.size();) {
            ready[(next_write + batch.size()) % window] = nullptr;
            batch.push_back(c);
          }
          if (batch.empty()) break;
          lock.unlock();
          for (const chunk_buffer* c : batch) write(*c);
          // Flushed now: an answer is never held back waiting for more input,
          // and a failed write stops the stream at once.
          if (!out.flush()) {
            const int e = errno;  // this thread's: say it here
            throw output_error(std::string("cannot write the output") + (e ? std::string(": ") + std::strerror(e) : ""));
          }
          lock.lock();
          for (const chunk_buffer* c : batch) buffered -= c->input.size();
          spare.insert(spare.end(), batch.begin(), batch.end());
          next_write += batch.size();
          room.notify_all();
        }
        writing = false;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
      room.notify_all();
    }
  };

  std::vector<std::thread> helpers;
  for (unsigned t = 1; t < threads; ++t) helpers.emplace_back(run, t);
  run(0);
  for (auto& t : helpers) t.join();
  if (error) std::rethrow_exception(error);
  if (options.progress && written > 0) std::fprintf(stderr, "\rconcur: %zu lines\n", written);
  out.flush();
  if (read_error) std::rethrow_exception(read_error);
  return failures;
}

}  // namespace
}  // namespace concur
