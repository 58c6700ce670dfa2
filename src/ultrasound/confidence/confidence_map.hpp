#pragma once
// Per-pixel ultrasound confidence after Karamalis et al. (MedIA 2012): the probability that a
// random walker leaving a pixel reaches the transducer (the first row, the source, confidence
// 1) before the bottom (the sink, 0), on the 8-connected image graph with edge weights
//   w_ij = exp(-beta (|g_i - g_j| / max|dg| + gamma_ij)) + 1e-6,
//   g = I exp(-alpha depth)           (I in [0, 1], depth normalised to [0, 1]: Beer-Lambert),
//   gamma_ij = 0 vertical, gamma horizontal, sqrt(2) gamma diagonal.
// The map solves the Dirichlet problem L_UU x = -L_US x_S (sparse, symmetric positive definite)
// by conjugate gradients, warm-started from the last frame's solution (consecutive frames differ
// little). The preconditioner solves each scan line's vertical chain exactly (a tridiagonal
// solve per column): the weights span 1e-6 .. 1 (a shadow below a bright edge is a chain cut
// off from the source), which a diagonal or incomplete-Cholesky preconditioner leaves as
// near-null modes that stall the residual while the error is large. Convergence is measured in
// the preconditioner's norm (sqrt(r^T M^-1 r) relative to that of the right-hand side). For
// speed the graph is built on the image averaged over `downsample` rows; the map is upsampled
// back to the image's size.
//
// compute() allocates only on the first frame of a size. Not for the RT path.
#include <vector>

#include "board/board.hpp"
#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

class ConfidenceMap {
 public:
  // Throws std::invalid_argument naming the parameter for a graph too small to solve.
  ConfidenceMap(const board::UsConfidence& params, int width, int height);

  // The map for `image` (its size must be the one constructed for), width x height row-major in
  // [0, 1], into `confidence`.
  void compute(const UsImage& image, std::vector<float>& confidence);
  // Drops the warm start (the next frame starts from a depth ramp).
  void reset();

  int lastIterations() const { return iterations_; }
  double lastError() const { return error_; }  // relative residual reached
  int graphWidth() const { return width_; }
  int graphHeight() const { return rows_; }

 private:
  // Padded layouts (one zero column each side): weights per graph node, vectors per unknown
  // (graph rows 1 .. rows-2) with a zero row above and below (the seeds are in the right-hand
  // side), so the 9-point operator and the column solves run without branches.
  std::size_t node(int graph_row, int u) const {
    return static_cast<std::size_t>(graph_row) * stride_ + u + 1;
  }
  void apply(const std::vector<double>& in, std::vector<double>& out) const;  // L_UU in
  void precondition(const std::vector<double>& in, std::vector<double>& out) const;
  void solve();

  board::UsConfidence params_;
  int width_ = 0, height_ = 0;  // image
  int rows_ = 0;                // graph rows (image rows / downsample)
  int stride_ = 0;              // width + 2
  std::vector<double> g_;       // attenuated intensity per graph node
  // Edge weights from node (r, u) to its east, south, south-east and south-west neighbours.
  std::vector<double> east_, south_, south_east_, south_west_;
  std::vector<double> degree_, rhs_, x_;
  std::vector<double> factor_c_, factor_m_;  // Thomas factorisation of the column chains
  std::vector<double> r_, z_, p_, q_;        // conjugate-gradient work vectors
  bool warm_ = false;
  int iterations_ = 0;
  double error_ = 0.0;
};

// Mean of a confidence map over its central lines (central_fraction of the width, the full
// depth): the figure image-guided contact compares with the board's threshold.
double meanCentralConfidence(const std::vector<float>& confidence, int width, int height,
                             double central_fraction);

}  // namespace ius::ultrasound
