#include "simulation/trace.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

#include "common/errors.h"
#include "common/input_file.h"
#include "simulation/closed_loop.h"

namespace ecpd::simulation {
namespace {

constexpr std::size_t kAlign = 8;         // doubles: 64 bytes
constexpr std::size_t kWindowShift = 20;  // 1 MiB chunks stay mapped around the last row read
constexpr std::size_t kFirstMapping = 1u << 20;   // bytes
constexpr std::size_t kBufferBytes = 256u << 10;  // rows go to the file this many bytes at a time

std::size_t aligned(std::size_t doubles) { return (doubles + kAlign - 1) / kAlign * kAlign; }

std::size_t pageAligned(std::size_t bytes) {
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  return (bytes + page - 1) / page * page;
}

const Eigen::VectorXd& vectorOf(const TraceRow& row, int i) {
  const Eigen::VectorXd* v[TraceLayout::kVectors] = {&row.q,  &row.qd, &row.q_ref,  &row.tau,
                                                     &row.kp, &row.kd, &row.tau_cmd};
  return *v[i];
}

const char* kVectorNames[TraceLayout::kVectors] = {"q",  "qd", "q_ref",  "tau",
                                                   "kp", "kd", "tau_cmd"};

TraceLayout layoutFor(const TraceRow& row) {
  TraceLayout l;
  std::size_t at = 0;
  for (int i = 0; i < TraceLayout::kVectors; ++i) {
    l.length[i] = vectorOf(row, i).size();
    l.vector[i] = at;
    at += aligned(static_cast<std::size_t>(l.length[i]));
  }
  l.scalars = at;
  l.stride = aligned(at + TraceLayout::kScalars + kBudgetTerms);
  return l;
}

// The folder of the temporary file: $TMPDIR, else /tmp.
std::string temporaryFolder() {
  const char* dir = std::getenv("TMPDIR");
  return dir && *dir ? dir : "/tmp";
}

[[noreturn]] void fail(const std::string& folder, const std::string& what, int error,
                       const char* remedy = "free space there or set TMPDIR to another folder") {
  throw ResourceError(fmt::format("the trace's temporary file in {}: {} ({}); {}",
                                  printableForMessage(folder), what, std::strerror(error), remedy));
}

}  // namespace

template <bool Mutable>
TraceRow BasicTraceView<Mutable>::copy() const {
  TraceRow row;
  row.t = t;
  row.q = q, row.qd = qd, row.q_ref = q_ref, row.tau = tau, row.kp = kp, row.kd = kd,
  row.tau_cmd = tau_cmd;
  row.T = T, row.U = U, row.L = L, row.L_ctrl = L_ctrl, row.r = r, row.r_T = r_T, row.a = a,
  row.b = b, row.s = s;
  row.V = V, row.Vdot_formula = Vdot_formula, row.Vdot_measured = Vdot_measured, row.P_ext = P_ext;
  row.stop_energy = stop_energy;
  row.dV_flow = dV_flow;
  std::copy(budget, budget + kBudgetTerms, row.budget);
  row.dV_gain = dV_gain;
  row.dV_reference = dV_reference;
  return row;
}
template class BasicTraceView<false>;
template class BasicTraceView<true>;

Trace::~Trace() { release(); }

void Trace::release() noexcept {
  if (map_) ::munmap(map_, mapped_);
  closeFile();
  map_ = nullptr;
  mapped_ = 0;
  rows_ = 0;
  written_ = 0;
  buffer_.reset();
}

void Trace::FreeBuffer::operator()(double* p) const noexcept { std::free(p); }

Trace::Trace(const Trace& other) : reserved_(other.reserved_) {
  layout_ = other.layout_;
  if (other.rows_ == 0) return;
  open();
  // In pieces, dropping the source's pages behind, like any other pass over it; a piece lies
  // in the source's file or in its buffer, not across both.
  const std::size_t per =
      std::max<std::size_t>(1, (std::size_t{1} << kWindowShift) / other.rowBytes());
  for (std::size_t k = 0; k < other.rows_;) {
    const std::size_t end = k < other.written_ ? other.written_ : other.rows_;
    const std::size_t n = std::min(per, end - k);
    writeRows(other.row(k), n);
    k += n;
  }
}

Trace& Trace::operator=(const Trace& other) {
  if (this != &other) *this = Trace(other);
  return *this;
}

Trace::Trace(Trace&& o) noexcept
    : layout_(o.layout_),
      fd_(o.fd_),
      folder_(std::move(o.folder_)),
      map_(o.map_),
      mapped_(o.mapped_),
      rows_(o.rows_),
      written_(o.written_),
      buffer_(std::move(o.buffer_)),
      reserved_(o.reserved_) {
  o.fd_ = -1, o.map_ = nullptr, o.mapped_ = 0, o.rows_ = 0, o.written_ = 0;
}

Trace& Trace::operator=(Trace&& o) noexcept {
  if (this == &o) return *this;
  release();
  layout_ = o.layout_, fd_ = o.fd_, folder_ = std::move(o.folder_), map_ = o.map_,
  mapped_ = o.mapped_;
  rows_ = o.rows_, written_ = o.written_, buffer_ = std::move(o.buffer_), reserved_ = o.reserved_;
  window_.store(~std::size_t{0}, std::memory_order_relaxed);
  o.fd_ = -1, o.map_ = nullptr, o.mapped_ = 0, o.rows_ = 0, o.written_ = 0;
  return *this;
}

void Trace::open() {
  folder_ = temporaryFolder();
  // A file without a name: nothing to remove, whatever ends the process.
  fd_ = ::open(folder_.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ < 0) {  // a file system without O_TMPFILE: a random name, unlinked at once
    std::string pattern = folder_ + "/.ecpd-trace.XXXXXX";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ < 0)
      fail(folder_, "cannot create it", errno, "set TMPDIR to a folder ecpd may write in");
    ::unlink(name.data());
  }
}

void Trace::writeRows(const double* data, std::size_t rows) {
  const std::size_t at = written_ * rowBytes(), bytes = rows * rowBytes();
  const char* p = reinterpret_cast<const char*>(data);
  for (std::size_t done = 0; done < bytes;) {
    const ssize_t wrote = ::pwrite(fd_, p + done, bytes - done, static_cast<off_t>(at + done));
    if (wrote < 0) {
      if (errno == EINTR) continue;
      // The rows the file took whole stay; the rest (a partial row, the buffer) go.
      written_ += done / rowBytes();
      rows_ = written_;
      mapAtLeast(written_ * rowBytes());
      fail(folder_, fmt::format("writing failed after {} rows", rows_), errno);
    }
    done += static_cast<std::size_t>(wrote);
  }
  written_ += rows;
  rows_ = std::max(rows_, written_);
  mapAtLeast(at + bytes);
}

void Trace::flush() {
  if (written_ == rows_) return;
  const std::size_t rows = rows_ - written_;
  writeRows(buffer_.get(), rows);
}

void Trace::mapAtLeast(std::size_t bytes) {
  if (bytes <= mapped_) return;
  const std::size_t want = pageAligned(std::max({bytes, 2 * mapped_, kFirstMapping}));
  void* p = map_ ? ::mremap(map_, mapped_, want, MREMAP_MAYMOVE)
                 : ::mmap(nullptr, want, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
  if (p == MAP_FAILED) fail(folder_, fmt::format("cannot map {} bytes of it", want), errno);
  map_ = static_cast<double*>(p);
  mapped_ = want;
  window_.store(~std::size_t{0}, std::memory_order_relaxed);
}

void Trace::closeFile() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Trace::seal() {
  if (fd_ >= 0) flush();
  closeFile();
  buffer_.reset();  // its memory too
}

void Trace::push_back(const TraceRow& row) {
  if (fd_ < 0 && rows_ > 0) *this = Trace(*this);  // sealed: a file of its own again
  if (rows_ == 0) {
    if (fd_ < 0) open();
    layout_ = layoutFor(row);
    if (reserved_ >
        0) {  // claim the disk space now (KEEP_SIZE: the file's size stays that of its rows)
      const off_t bytes = static_cast<off_t>(reserved_ * rowBytes());
      if (::fallocate(fd_, FALLOC_FL_KEEP_SIZE, 0, bytes) != 0 && errno != EOPNOTSUPP &&
          errno != ENOSYS)
        fail(folder_,
             fmt::format("cannot claim {:.3g} MiB for {} rows", bytes / 1048576.0, reserved_),
             errno);
    }
  }
  for (int i = 0; i < TraceLayout::kVectors; ++i)
    if (vectorOf(row, i).size() != layout_.length[i])
      throw std::logic_error(fmt::format("Trace::push_back: {} has {} values, the trace's rows {}",
                                         kVectorNames[i], vectorOf(row, i).size(),
                                         layout_.length[i]));
  const std::size_t per_buffer = std::max<std::size_t>(1, kBufferBytes / rowBytes());
  if (rows_ - written_ == per_buffer) flush();
  if (!buffer_) {
    buffer_.reset(
        static_cast<double*>(std::aligned_alloc(kAlign * sizeof(double), per_buffer * rowBytes())));
    if (!buffer_) throw std::bad_alloc();
  }
  double* const out = buffer_.get() + (rows_ - written_) * layout_.stride;
  std::fill(out, out + layout_.stride, 0.0);
  for (int i = 0; i < TraceLayout::kVectors; ++i) {
    const Eigen::VectorXd& v = vectorOf(row, i);
    std::copy(v.data(), v.data() + v.size(), out + layout_.vector[i]);
  }
  const double scalars[TraceLayout::kScalars] = {row.t,
                                                 row.T,
                                                 row.U,
                                                 row.L,
                                                 row.L_ctrl,
                                                 row.r,
                                                 row.r_T,
                                                 row.a,
                                                 row.b,
                                                 row.s,
                                                 row.V,
                                                 row.Vdot_formula,
                                                 row.Vdot_measured,
                                                 row.P_ext,
                                                 row.stop_energy,
                                                 row.dV_flow,
                                                 row.dV_gain,
                                                 row.dV_reference};
  double* at = out + layout_.scalars;
  std::copy(scalars, scalars + TraceLayout::kScalars, at);
  std::copy(row.budget, row.budget + kBudgetTerms, at + TraceLayout::kScalars);
  ++rows_;
}

double* Trace::row(std::size_t k) const {
  if (k >= rows_) throw std::out_of_range(fmt::format("Trace: row {} of {}", k, rows_));
  if (k >= written_)  // not in the file yet
    return buffer_.get() + (k - written_) * layout_.stride;
  const std::size_t offset = k * rowBytes();
  // Keep the pages within a chunk of this row mapped and let the kernel have the others back:
  // on a shared file mapping MADV_DONTNEED drops only the mapping, never the content (a later
  // read maps the page again from the page cache), so views handed out earlier stay valid.
  const std::size_t chunk = offset >> kWindowShift;
  std::size_t last = window_.load(std::memory_order_relaxed);
  if (chunk != last && window_.compare_exchange_strong(last, chunk, std::memory_order_relaxed)) {
    char* base = reinterpret_cast<char*>(map_);
    const std::size_t lo = chunk > 0 ? (chunk - 1) << kWindowShift : 0, hi = (chunk + 2)
                                                                             << kWindowShift;
    if (lo > 0) ::madvise(base, std::min(lo, mapped_), MADV_DONTNEED);
    if (hi < mapped_) ::madvise(base + hi, mapped_ - hi, MADV_DONTNEED);
  }
  return map_ + k * layout_.stride;
}

}  // namespace ecpd::simulation
