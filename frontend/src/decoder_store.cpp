#include "decoder_store.hpp"

#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

#include "nefsim/core/decoder_solve.hpp"
#include "nefsim/core/errors.hpp"

namespace nefsim::frontend {
namespace {

constexpr std::uint32_t kFormat = 2;  // bump when the stored layout changes
constexpr char kMagic[8] = {'n', 'e', 'f', 's', 'i', 'm', 'D', 'C'};

struct Header {
  char magic[8];
  std::uint32_t format;
  std::uint32_t method_bytes;
  std::uint64_t identity[2];
  std::int64_t rows, cols, n_rmses;
};
static_assert(sizeof(Header) == 56, "the header has no padding, so its bytes are its fields'");
constexpr std::size_t kChecksumBytes = 16;

// Two FNV-1a streams with different offset bases: 128 bits, ample for a cache's keys and for
// telling a damaged entry from a good one (this is no defence against a forger, who could
// also write decoders that check out).
struct Hash128 {
  std::uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      a = (a ^ c[i]) * 1099511628211ull;
      b = (b ^ c[i]) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);
    bytes(s.data(), s.size());
  }
  template <class M>
  void matrix(const M& m) {
    const std::int64_t shape[2] = {m.rows(), m.cols()};
    bytes(shape, sizeof shape);
    bytes(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
  }
  std::string hex() const {
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx", static_cast<unsigned long long>(a),
                  static_cast<unsigned long long>(b));
    return out;
  }
};

// "path:size:mtime" of a file's real path, or empty when it does not exist.
std::string file_stamp(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(path, ec);
  struct stat st {};
  if (ec || ::stat(real.c_str(), &st) != 0) return {};
  return real.string() + ":" + std::to_string(st.st_size) + ":" +
         std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

// The GNU build-id note of the loaded object (executable or shared library) holding `code`;
// for an object linked without one, its file's stamp, which a relink changes too.
std::string code_identity(const void* code) {
  struct Search {
    std::uintptr_t code;
    std::string id;
  } search{reinterpret_cast<std::uintptr_t>(code), {}};
  dl_iterate_phdr(
      [](dl_phdr_info* object, std::size_t, void* data) -> int {
        auto& s = *static_cast<Search*>(data);
        bool holds = false;
        for (int i = 0; i < object->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = object->dlpi_phdr[i];
          const std::uintptr_t lo = object->dlpi_addr + ph.p_vaddr;
          holds = holds || (ph.p_type == PT_LOAD && s.code >= lo && s.code < lo + ph.p_memsz);
        }
        if (!holds) return 0;
        const auto align4 = [](std::size_t n) { return (n + 3) & ~std::size_t{3}; };
        for (int i = 0; i < object->dlpi_phnum; ++i) {
          const ElfW(Phdr)& ph = object->dlpi_phdr[i];
          if (ph.p_type != PT_NOTE) continue;
          // dl_iterate_phdr gives the object's load address as an integer.
          const char* p = reinterpret_cast<const char*>(  // NOLINT(performance-no-int-to-ptr)
              object->dlpi_addr + ph.p_vaddr);
          const char* end = p + ph.p_memsz;
          while (p + sizeof(ElfW(Nhdr)) <= end) {
            ElfW(Nhdr) note;
            std::memcpy(&note, p, sizeof note);
            const char* name = p + sizeof note;
            const char* desc = name + align4(note.n_namesz);
            if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 &&
                std::memcmp(name, "GNU", 4) == 0 && desc + note.n_descsz <= end) {
              s.id.assign(desc, note.n_descsz);
              return 1;
            }
            p = desc + align4(note.n_descsz);
          }
        }
        s.id = file_stamp(object->dlpi_name[0] ? object->dlpi_name : "/proc/self/exe");
        return 1;
      },
      &search);
  return search.id;
}

// The CPU's vendor, family, model, features and brand: the LIF kernels and OpenBLAS pick their
// kernels from these, and different kernels round differently.
std::string cpu_identity() {
  std::string s;
#if defined(__x86_64__) || defined(__i386__)
  const auto leaf = [&](unsigned l, bool keep_ebx) {
    unsigned r[4] = {};
    if (!__get_cpuid_count(l, 0, &r[0], &r[1], &r[2], &r[3])) return;
    if (!keep_ebx) r[1] = 0;  // leaf 1's ebx holds the APIC id, which differs from core to core
    s.append(reinterpret_cast<const char*>(r), sizeof r);
  };
  leaf(0, true);
  leaf(1, false);
  leaf(7, true);
  for (unsigned l = 0x80000002u; l <= 0x80000004u; ++l) leaf(l, true);
#endif
  return s;
}

// The OpenBLAS file the dynamic loader will find. Core loads it at the first solve, which a hit
// never reaches, so it is looked up where the loader looks on Debian: LD_LIBRARY_PATH, then
// the system's folders. Its real path follows Debian's alternatives to the variant in use.
std::string openblas_stamp() {
  std::vector<std::string> dirs;
  if (const char* p = std::getenv("LD_LIBRARY_PATH")) {
    for (std::string rest = p; !rest.empty();) {
      const std::size_t colon = rest.find(':');
      dirs.push_back(rest.substr(0, colon));
      rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    }
  }
  for (const char* d : {"/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu", "/lib64",
                        "/usr/lib64", "/lib", "/usr/lib"})
    dirs.emplace_back(d);
  for (const std::string& d : dirs)
    if (std::string stamp = file_stamp(d + "/libopenblas.so.0"); !stamp.empty()) return stamp;
  return {};
}

bool printable(std::string_view s) {
  for (const char c : s)
    if (c < 0x20 || c > 0x7e) return false;
  return true;
}

std::size_t entry_bytes(Eigen::Index rows, Eigen::Index cols, std::size_t method_bytes) {
  // The decoders and the RMSEs.
  const auto values = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols + 1);
  return sizeof(Header) + values * sizeof(double) + method_bytes + kChecksumBytes;
}

using Digest = std::array<std::uint64_t, 2>;

Digest checksum(std::string_view bytes) {
  Hash128 h;
  h.bytes(bytes.data(), bytes.size());
  return {h.a, h.b};
}

void warn(const std::string& message) {
  std::fprintf(stderr, "warning: %s; solving it again\n", message.c_str());
}

// The file's bytes, or nothing when there is no file; refuses one larger than `limit` unread.
std::optional<std::string> read_bounded(const std::string& file, std::size_t limit) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) return std::nullopt;
  const auto fail = [&](const std::string& why) {
    if (fd >= 0) ::close(fd);
    return Error("decoder cache entry '" + file + "': " + why);
  };
  if (fd < 0) throw fail(std::string("cannot open it: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw fail(std::string("cannot stat it: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw fail("is not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > limit)
    throw fail("is " + std::to_string(size) + " bytes; an entry for this problem has at most " +
               std::to_string(limit));
  std::string bytes(size, '\0');
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::read(fd, bytes.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw fail(std::string("cannot read it: ") + std::strerror(errno));
    if (n == 0) throw fail("shrank while it was read");
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return bytes;
}

// false with errno set when a write fails.
bool write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

namespace decoder_entry {

const Identity& build_identity() {
  static const Identity id = [] {
    Hash128 h;
    h.bytes(&kFormat, sizeof kFormat);
    h.text(code_identity(reinterpret_cast<const void*>(&solve_decoders)));
    h.text(cpu_identity());
    h.text(openblas_stamp());
    return Identity{h.a, h.b};
  }();
  return id;
}

std::size_t max_bytes(Eigen::Index rows, Eigen::Index cols) {
  return entry_bytes(rows, cols, kMaxMethodBytes);
}

std::string encode(const Eigen::MatrixXd& d, const SolveInfo& info, const Identity& identity) {
  if (info.method.size() > kMaxMethodBytes || !printable(info.method) ||
      info.rmses.size() != d.rows())
    throw InternalError("decoder cache: a solve reported method '" + info.method + "' and " +
                        std::to_string(info.rmses.size()) + " RMSEs for " +
                        std::to_string(d.rows()) + " dimensions");
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format = kFormat;
  h.method_bytes = static_cast<std::uint32_t>(info.method.size());
  h.identity[0] = identity[0];
  h.identity[1] = identity[1];
  h.rows = d.rows();
  h.cols = d.cols();
  h.n_rmses = info.rmses.size();
  std::string out(reinterpret_cast<const char*>(&h), sizeof h);
  out.append(reinterpret_cast<const char*>(d.data()),
             static_cast<std::size_t>(d.size()) * sizeof(double));
  out.append(reinterpret_cast<const char*>(info.rmses.data()),
             static_cast<std::size_t>(info.rmses.size()) * sizeof(double));
  out.append(info.method);
  const Digest sum = checksum(out);
  out.append(reinterpret_cast<const char*>(sum.data()), kChecksumBytes);
  return out;
}

Entry decode(std::string_view bytes, const std::string& name, Eigen::Index rows, Eigen::Index cols,
             const Identity& identity) {
  const auto fail = [&](const std::string& why) {
    throw Error("decoder cache entry '" + name + "': " + why);
  };
  if (bytes.size() < sizeof(Header) + kChecksumBytes)
    fail("is " + std::to_string(bytes.size()) +
         " bytes, too short for an entry's header and checksum");
  Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    fail("is not a decoder cache entry (no 'nefsimDC' at its start)");
  if (h.format != kFormat)
    fail("has format version " + std::to_string(h.format) + "; this nefsim reads version " +
         std::to_string(kFormat));
  if (h.identity[0] != identity[0] || h.identity[1] != identity[1])
    fail("was written by another build of nefsim, or on another CPU or OpenBLAS");
  if (h.rows != rows || h.cols != cols || h.n_rmses != rows)
    fail("holds " + std::to_string(h.rows) + " x " + std::to_string(h.cols) + " decoders and " +
         std::to_string(h.n_rmses) + " RMSEs; the problem needs " + std::to_string(rows) + " x " +
         std::to_string(cols) + " and " + std::to_string(rows));
  if (h.method_bytes > kMaxMethodBytes)
    fail("has a method name of " + std::to_string(h.method_bytes) + " bytes (at most " +
         std::to_string(kMaxMethodBytes) + ")");
  // The sizes are the problem's now, so this cannot overflow, and nothing was allocated yet.
  const std::size_t expected = entry_bytes(rows, cols, h.method_bytes);
  if (bytes.size() != expected)
    fail("is " + std::to_string(bytes.size()) + " bytes; its header describes " +
         std::to_string(expected));
  const std::string_view body = bytes.substr(0, expected - kChecksumBytes);
  Digest stored;
  std::memcpy(stored.data(), bytes.data() + body.size(), kChecksumBytes);
  if (stored != checksum(body)) fail("its checksum does not match its contents (altered or torn)");
  Entry e;
  e.decoders.resize(rows, cols);
  e.info.rmses.resize(rows);
  const char* p = body.data() + sizeof h;
  std::memcpy(e.decoders.data(), p, static_cast<std::size_t>(e.decoders.size()) * sizeof(double));
  p += static_cast<std::size_t>(e.decoders.size()) * sizeof(double);
  std::memcpy(e.info.rmses.data(), p, static_cast<std::size_t>(rows) * sizeof(double));
  p += static_cast<std::size_t>(rows) * sizeof(double);
  const std::string_view method(p, h.method_bytes);
  if (!e.decoders.allFinite() || !e.info.rmses.allFinite() || (e.info.rmses.array() < 0).any())
    fail("holds a non-finite decoder or a negative or non-finite RMSE");
  if (!printable(method)) fail("has a method name that is not printable ASCII");
  e.info.method = std::string(method) + " (from the decoder cache)";
  e.info.seconds = 0.0;
  return e;
}

}  // namespace decoder_entry

std::string DecoderStore::key(const BuiltEnsemble& pre, const Solver& solver,
                              const Eigen::MatrixXd& eval_points, const Eigen::MatrixXd& targets) {
  Hash128 h;
  h.text(pre.neuron->describe());
  h.text(solver.describe());
  h.matrix(pre.encoders);
  h.matrix(pre.intercepts);
  h.matrix(pre.scaled_encoders);
  h.matrix(pre.bias);
  h.matrix(eval_points);
  h.matrix(targets);
  return h.hex();
}

std::optional<Eigen::MatrixXd> DecoderStore::load(const std::string& key, Eigen::Index rows,
                                                  Eigen::Index cols, SolveInfo& info) const {
  const std::string file = path(key);
  try {
    const std::optional<std::string> bytes =
        read_bounded(file, decoder_entry::max_bytes(rows, cols));
    if (!bytes) return std::nullopt;
    decoder_entry::Entry e =
        decoder_entry::decode(*bytes, file, rows, cols, decoder_entry::build_identity());
    info = std::move(e.info);
    return std::move(e.decoders);
  } catch (const Error& e) {
    warn(e.what());
    return std::nullopt;
  }
}

void DecoderStore::save(const std::string& key, const Eigen::MatrixXd& d,
                        const SolveInfo& info) const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error("decoder cache: cannot create '" + dir_ + "': " + ec.message());
  const std::string bytes = decoder_entry::encode(d, info, decoder_entry::build_identity());
  const std::string file = path(key);
  std::string tmp = file + ".tmp.XXXXXX";  // unique per call: rows and threads never share one
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0)
    throw Error("decoder cache: cannot create a file in '" + dir_ + "': " + std::strerror(errno));
  const auto fail = [&](const std::string& what) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return Error("decoder cache: cannot " + what + ": " + why);
  };
  const bool written = write_all(fd, bytes);
  // Closed whether or not the write failed; close reports a delayed write error (a full disk).
  if (::close(fd) != 0 || !written) throw fail("write '" + tmp + "'");
  if (::rename(tmp.c_str(), file.c_str()) != 0) throw fail("move '" + tmp + "' to '" + file + "'");
}

}  // namespace nefsim::frontend
