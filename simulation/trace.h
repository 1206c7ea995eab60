#pragma once
// A run's trace, kept in a file rather than on the heap, so that a run's memory does not grow
// with its length (issue 9). Rows of doubles of one fixed width are appended to a temporary
// file that has no name (O_TMPFILE in $TMPDIR, else /tmp; or created and unlinked at once), so
// it never outlives the process, whatever ends it. They are read back through a shared mapping
// of the file, as views whose members carry TraceRow's names: `row.q` is an
// Eigen::Map<const Eigen::VectorXd>, `row.T` a double, `row.budget[b]` a double. Each vector of
// a row starts on a 64-byte boundary, as Eigen's own vectors do, so that Eigen reduces a mapped
// vector in the same order as a VectorXd and the results stay the same bit for bit.
//
// Rows are appended to a buffer of 256 KiB first and written to the file a buffer at a time
// (one write call for ~370 rows of 7 joints, not one a row: the tuner's 10,001-row runs spent
// 14 % of their time in write calls); the rows still in the buffer are read from it. seal()
// writes what is left.
//
// The kernel keeps the pages read in the page cache; the trace drops its own mapping of the
// pages more than 1 MiB away from the last row it handed out, so a pass over a long trace
// costs about 3 MiB of the process's memory, not the trace's size.
//
// Like std::vector: push_back (and copying or moving into it) invalidates the views handed
// out before; a view stays valid as long as the trace does otherwise. Reading from several
// threads at once is safe; writing (push_back, a mutable view) is not.
#include <Eigen/Core>

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>

namespace ecpd::simulation {

struct TraceRow;  // closed_loop.h: one row as the closed loop builds it

// Where a row's fields lie in the file, in doubles from the row's start. The vectors' lengths
// are set by the first row appended (usually all the chain's dof; a vector may be empty).
struct TraceLayout {
  static constexpr int kVectors = 7;   // q, qd, q_ref, tau, kp, kd, tau_cmd
  static constexpr int kScalars = 18;  // t, T, U, L, L_ctrl, r, r_T, a, b, s, V, Vdot_formula,
      // Vdot_measured, P_ext, stop_energy, dV_flow, dV_gain, dV_reference
  Eigen::Index length[kVectors] = {};
  std::size_t vector[kVectors] = {};
  std::size_t scalars = 0;  // then the budget terms
  std::size_t stride = 0;   // doubles a row, a multiple of 8 (64 bytes)
};

// A row of a trace: `Mutable` views write through to the file (the tests corrupt rows so).
template <bool Mutable>
class BasicTraceView {
  using D = std::conditional_t<Mutable, double, const double>;
  using Vector = Eigen::Map<std::conditional_t<Mutable, Eigen::VectorXd, const Eigen::VectorXd>>;

 public:
  BasicTraceView(D* row, const TraceLayout& l)
      : t(row[l.scalars]),
        q(row + l.vector[0], l.length[0]),
        qd(row + l.vector[1], l.length[1]),
        q_ref(row + l.vector[2], l.length[2]),
        tau(row + l.vector[3], l.length[3]),
        kp(row + l.vector[4], l.length[4]),
        kd(row + l.vector[5], l.length[5]),
        tau_cmd(row + l.vector[6], l.length[6]),
        T(row[l.scalars + 1]),
        U(row[l.scalars + 2]),
        L(row[l.scalars + 3]),
        L_ctrl(row[l.scalars + 4]),
        r(row[l.scalars + 5]),
        r_T(row[l.scalars + 6]),
        a(row[l.scalars + 7]),
        b(row[l.scalars + 8]),
        s(row[l.scalars + 9]),
        V(row[l.scalars + 10]),
        Vdot_formula(row[l.scalars + 11]),
        Vdot_measured(row[l.scalars + 12]),
        P_ext(row[l.scalars + 13]),
        stop_energy(row[l.scalars + 14]),
        dV_flow(row[l.scalars + 15]),
        budget(row + l.scalars + TraceLayout::kScalars),
        dV_gain(row[l.scalars + 16]),
        dV_reference(row[l.scalars + 17]) {}
  template <bool M, class = std::enable_if_t<M && !Mutable>>
  BasicTraceView(const BasicTraceView<M>& o)  // a mutable view as a read-only one
      : t(o.t),
        q(o.q.data(), o.q.size()),
        qd(o.qd.data(), o.qd.size()),
        q_ref(o.q_ref.data(), o.q_ref.size()),
        tau(o.tau.data(), o.tau.size()),
        kp(o.kp.data(), o.kp.size()),
        kd(o.kd.data(), o.kd.size()),
        tau_cmd(o.tau_cmd.data(), o.tau_cmd.size()),
        T(o.T),
        U(o.U),
        L(o.L),
        L_ctrl(o.L_ctrl),
        r(o.r),
        r_T(o.r_T),
        a(o.a),
        b(o.b),
        s(o.s),
        V(o.V),
        Vdot_formula(o.Vdot_formula),
        Vdot_measured(o.Vdot_measured),
        P_ext(o.P_ext),
        stop_energy(o.stop_energy),
        dV_flow(o.dV_flow),
        budget(o.budget),
        dV_gain(o.dV_gain),
        dV_reference(o.dV_reference) {}

  D& t;
  Vector q, qd, q_ref, tau, kp, kd;
  Vector tau_cmd;
  D &T, &U, &L, &L_ctrl, &r, &r_T, &a, &b, &s;
  D &V, &Vdot_formula, &Vdot_measured, &P_ext;
  D& stop_energy;
  D& dV_flow;
  D* budget;  // kBudgetTerms of them
  D& dV_gain;
  D& dV_reference;

  // The row as closed_loop.h's TraceRow (on the heap).
  TraceRow copy() const;
};
using TraceView = BasicTraceView<false>;
using MutableTraceView = BasicTraceView<true>;

class Trace {
 public:
  template <bool Mutable>
  class Iterator {
    using Owner = std::conditional_t<Mutable, Trace, const Trace>;

   public:
    using value_type = BasicTraceView<Mutable>;
    using difference_type = std::ptrdiff_t;
    Iterator(Owner* trace, std::size_t k) : trace_(trace), k_(k) {}
    value_type operator*() const { return (*trace_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator==(const Iterator& o) const { return k_ == o.k_; }
    bool operator!=(const Iterator& o) const { return k_ != o.k_; }

   private:
    Owner* trace_;
    std::size_t k_;
  };

  Trace() = default;
  ~Trace();
  Trace(const Trace& other);  // a file of its own with the same rows
  Trace& operator=(const Trace& other);
  Trace(Trace&& other) noexcept;
  Trace& operator=(Trace&& other) noexcept;

  // Appends a row: its vectors must have the lengths of the first row's. Throws ResourceError
  // (common/errors.h) if the file cannot be created or written (a full disk); the trace then
  // holds the rows the file took whole.
  void push_back(const TraceRow& row);
  // Says how many rows will follow: their disk space is claimed when the first row comes
  // (fallocate), so that a full disk is found before the run rather than at its end.
  void reserve(std::size_t rows) { reserved_ = rows; }

  // Writes the buffered rows and closes the file, which lives on in the mapping until the trace
  // goes: a finished run holds no file descriptor and no buffer (a campaign keeps all of its
  // runs). A push_back after it copies the rows to a new file first. Throws ResourceError as
  // push_back does.
  void seal();

  std::size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  TraceView operator[](std::size_t k) const { return TraceView(row(k), layout_); }
  MutableTraceView operator[](std::size_t k) { return MutableTraceView(row(k), layout_); }
  TraceView front() const { return (*this)[0]; }
  TraceView back() const { return (*this)[rows_ - 1]; }
  MutableTraceView front() { return (*this)[0]; }
  MutableTraceView back() { return (*this)[rows_ - 1]; }
  Iterator<false> begin() const { return {this, 0}; }
  Iterator<false> end() const { return {this, rows_}; }
  Iterator<true> begin() { return {this, 0}; }
  Iterator<true> end() { return {this, rows_}; }

  // Bytes a row takes in the file (0 before the first row).
  std::size_t rowBytes() const { return layout_.stride * sizeof(double); }

 private:
  double* row(std::size_t k) const;
  void open();
  // Writes `rows` whole rows at the end of the file's rows (written_), then maps them.
  void writeRows(const double* data, std::size_t rows);
  void flush();  // the buffered rows to the file
  void mapAtLeast(std::size_t bytes);
  void closeFile() noexcept;
  void release() noexcept;

  TraceLayout layout_;
  int fd_ = -1;
  std::string folder_;       // where the file is (for messages)
  double* map_ = nullptr;    // the shared mapping of the file
  std::size_t mapped_ = 0;   // bytes mapped (may exceed the file's size)
  std::size_t rows_ = 0;     // in the file and the buffer
  std::size_t written_ = 0;  // in the file: rows [written_, rows_) are in buffer_
  struct FreeBuffer {
    void operator()(double* p) const noexcept;
  };
  // 256 KiB of rows, each on a 64-byte boundary as in the file.
  std::unique_ptr<double[], FreeBuffer> buffer_;
  std::size_t reserved_ = 0;
  mutable std::atomic<std::size_t> window_{~std::size_t{0}};  // the 1 MiB chunk last handed out
};

}  // namespace ecpd::simulation
