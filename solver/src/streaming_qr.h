// The R factor of a tall n x C matrix by Householder QR, streamed block by block:
// QR of [R_so_far; next rows] gives the R of all rows so far (the "TSQR" reduction). Same
// flops and the same stability as one Householder QR of the whole matrix, but the memory is
// one block, not n x C: no large allocation (on a VM each new page costs a fault) and the
// rows never need to be materialised. The normal equations are never formed.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>

namespace rig::solver::internal {

template <int Cols>
class StreamingQr {
 public:
  using Row = Eigen::Matrix<double, 1, Cols>;
  using Square = Eigen::Matrix<double, Cols, Cols>;

  // rows: how many rows will be added (sizes the block; any number may be added).
  explicit StreamingQr(Eigen::Index rows)
      : block_rows_(static_cast<int>(std::clamp<Eigen::Index>(rows, 1, kMaxBlockRows))),
        stack_(Eigen::MatrixXd::Zero(block_rows_ + Cols, Cols)) {}

  void add_row(const Row& row) {
    stack_.row(Cols + filled_) = row;
    if (++filled_ == block_rows_) reduce();
  }

  // R of every row added (upper triangular; rows beyond the number of rows added are zero).
  Square R() {
    reduce();
    return stack_.template topRows<Cols>();
  }

 private:
  static constexpr int kMaxBlockRows = 1024;  // 1024 x 10 doubles: fits in L2

  void reduce() {
    if (filled_ == 0) return;
    Eigen::Ref<Eigen::MatrixXd> active = stack_.topRows(Cols + filled_);
    const Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(active);  // in place
    stack_.template topRows<Cols>() =
        active.template topRows<Cols>().template triangularView<Eigen::Upper>();
    filled_ = 0;
  }

  int block_rows_;
  Eigen::MatrixXd stack_;
  int filled_ = 0;
};

}  // namespace rig::solver::internal
