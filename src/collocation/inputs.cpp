#include "hrom/collocation/inputs.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hrom::collocation {
namespace {
/// Appends offset + i, entry i of a block of n; std::invalid_argument naming `what` and i
/// unless 0 <= i < n.
void add_one(std::vector<int>& list, int offset, int i, int n, const char* what) {
  if (i < 0 || i >= n)
    throw std::invalid_argument(std::string("collocation: ") + what + " index " + std::to_string(i) +
                                (n > 0 ? " is out of range 0.." + std::to_string(n - 1) : " names none: there are 0"));
  list.push_back(offset + i);
}
/// Appends the whole block offset .. offset + n - 1.
void add_all(std::vector<int>& list, int offset, int n) {
  for (int i = 0; i < n; ++i) list.push_back(offset + i);
}
std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}
}  // namespace

PointInputs::PointInputs(int nx, int nu) : nx_(nx), nu_(nu) {
  if (nx < 1 || nu < 0)
    throw std::invalid_argument("collocation: PointInputs needs nx >= 1 and nu >= 0; got nx = " + std::to_string(nx) +
                                ", nu = " + std::to_string(nu));
}
PointInputs& PointInputs::state(int i) {
  add_one(list_, 0, i, nx_, "state");
  return *this;
}
PointInputs& PointInputs::states() {
  add_all(list_, 0, nx_);
  return *this;
}
PointInputs& PointInputs::control(int k) {
  add_one(list_, nx_, k, nu_, "control");
  return *this;
}
PointInputs& PointInputs::controls() {
  add_all(list_, nx_, nu_);
  return *this;
}
PointInputs& PointInputs::time() {
  add_all(list_, nx_ + nu_, 1);
  return *this;
}
std::vector<int> PointInputs::indices() const { return sorted_unique(list_); }

BoundaryInputs::BoundaryInputs(int nx) : nx_(nx) {
  if (nx < 1) throw std::invalid_argument("collocation: BoundaryInputs needs nx >= 1; got nx = " + std::to_string(nx));
}
BoundaryInputs& BoundaryInputs::initial_state(int i) {
  add_one(list_, 0, i, nx_, "initial state");
  return *this;
}
BoundaryInputs& BoundaryInputs::initial_states() {
  add_all(list_, 0, nx_);
  return *this;
}
BoundaryInputs& BoundaryInputs::final_state(int i) {
  add_one(list_, nx_, i, nx_, "final state");
  return *this;
}
BoundaryInputs& BoundaryInputs::final_states() {
  add_all(list_, nx_, nx_);
  return *this;
}
BoundaryInputs& BoundaryInputs::final_time() {
  add_all(list_, 2 * nx_, 1);
  return *this;
}
std::vector<int> BoundaryInputs::indices() const { return sorted_unique(list_); }

}  // namespace hrom::collocation
