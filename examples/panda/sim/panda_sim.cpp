// SPDX-License-Identifier: BSD-3-Clause
// The simulated Panda on MuJoCo 2.2.2 (panda_sim.hpp; docs/panda.md §7).
#include "panda_sim.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <memory>
#include <string>

namespace ergohand::panda::sim {

namespace {

/// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
/// backend reads mjData::warning instead, so the handler only counts.
std::atomic<long> g_warnings{0};
void count_warning(const char*) { ++g_warnings; }

/// Loads an MJCF text from memory through MuJoCo 2.2.2's virtual file system (the one place
/// that knows that API; MuJoCo 3 replaced it). mjVFS is about 2 MB: it lives on the heap.
mjModel* load_mjcf_from_memory(const std::string& xml, std::string& error) {
  const char* name = "ergohand_panda.xml";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    error = "could not create the in-memory file";
    return nullptr;
  }
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  std::array<char, 1024> err{};
  mjModel* m = mj_loadXML(name, vfs.get(), err.data(), static_cast<int>(err.size()));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) error = err.data();
  return m;
}

Isometry3d pose_of(const mjtNum* pos, const mjtNum* mat) noexcept {
  Isometry3d T = Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()(r) = pos[r];
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = mat[3 * r + c];  // MuJoCo: row-major
  }
  return T;
}

}  // namespace

int mujoco_version() noexcept { return mj_version(); }

struct PandaSim::Impl {
  ModelOptions options;
  bool compensate_object{true};
  std::string mjcf;
  mjModel* m{nullptr};
  mjData* d{nullptr};
  int flange_body{-1}, object_body{-1}, object_mocap{-1}, tcp_site{-1};
  std::array<int, 8> robot_bodies{};  // link1 … link7, flange
  double object_mass{0.0};
  std::array<double, 3> object_inertia{};
  bool holding{false};
  bool sensed{false};
  Isometry3d released_object{Isometry3d::Identity()};
  Dynamics dyn;
  Joints tau{Joints::Zero()};
  JointLimits limits{JointLimits::panda()};
  std::array<mjtNum, 3 * 7> jacp{};
  std::array<mjtNum, 7 * 7> full_mass{};

  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }

  /// −Σ m_b·J_bᵀ·g over the given body [Nm], added to out.
  void add_gravity(int body, Joints& out) noexcept {
    const double mass = m->body_mass[body];
    if (mass == 0.0) return;
    mj_jacBodyCom(m, d, jacp.data(), nullptr, body);
    for (int j = 0; j < 7; ++j)
      for (int r = 0; r < 3; ++r)
        out(j) -= mass * jacp[static_cast<std::size_t>(7 * r + j)] * m->opt.gravity[r];
  }

  void set_object_mass(bool on) noexcept {
    if (object_body < 0) return;
    m->body_mass[object_body] = on ? object_mass : 0.0;
    for (int k = 0; k < 3; ++k)
      m->body_inertia[3 * object_body + k] = on ? object_inertia[static_cast<std::size_t>(k)] : 0.0;
  }

  Isometry3d held_object_pose() const noexcept {
    return pose_of(d->xpos + 3 * object_body, d->xmat + 9 * object_body);
  }

  void update_mocap() noexcept {
    if (object_mocap < 0) return;
    const Isometry3d T = holding ? held_object_pose() : released_object;
    const Eigen::Quaterniond q(T.linear());
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * object_mocap + k] = T.translation()(k);
    d->mocap_quat[4 * object_mocap + 0] = q.w();
    d->mocap_quat[4 * object_mocap + 1] = q.x();
    d->mocap_quat[4 * object_mocap + 2] = q.y();
    d->mocap_quat[4 * object_mocap + 3] = q.z();
  }
};

PandaSim::PandaSim(const ModelOptions& options, bool compensate_object)
    : impl_(std::make_unique<Impl>()) {
  mju_user_warning = count_warning;
  Impl& s = *impl_;
  s.options = options;
  s.compensate_object = compensate_object;
  s.mjcf = panda_mjcf(options);  // validates
  std::string error;
  s.m = load_mjcf_from_memory(s.mjcf, error);
  if (s.m == nullptr) throw Error("sim.model", "MuJoCo refused the model: " + error);
  s.d = mj_makeData(s.m);
  if (s.d == nullptr) throw Error("sim.model", "MuJoCo could not allocate mjData");
  if (s.m->nv != 7 || s.m->nu != 7)
    throw Error("sim.model", "expected 7 joints and 7 motors, got nv = " + std::to_string(s.m->nv));
  for (int i = 0; i < 7; ++i) {
    const std::string name = "link" + std::to_string(i + 1);
    s.robot_bodies[static_cast<std::size_t>(i)] = mj_name2id(s.m, mjOBJ_BODY, name.c_str());
  }
  s.flange_body = mj_name2id(s.m, mjOBJ_BODY, "flange");
  s.robot_bodies[7] = s.flange_body;
  s.tcp_site = mj_name2id(s.m, mjOBJ_SITE, "tcp");
  s.object_body = mj_name2id(s.m, mjOBJ_BODY, "held_object");
  const int mocap_body = mj_name2id(s.m, mjOBJ_BODY, "object");
  s.object_mocap = mocap_body >= 0 ? s.m->body_mocapid[mocap_body] : -1;
  if (s.object_body >= 0) {
    s.object_mass = s.m->body_mass[s.object_body];
    for (int k = 0; k < 3; ++k)
      s.object_inertia[static_cast<std::size_t>(k)] = s.m->body_inertia[3 * s.object_body + k];
  }
  reset(libfranka_start_posture());
}

PandaSim::~PandaSim() = default;
PandaSim::PandaSim(PandaSim&&) noexcept = default;
PandaSim& PandaSim::operator=(PandaSim&&) noexcept = default;

void PandaSim::reset(const Joints& q, const std::string& field) {
  Impl& s = *impl_;
  require_within_limits(q, s.limits, field);
  mj_resetData(s.m, s.d);
  for (int i = 0; i < 7; ++i) s.d->qpos[i] = q(i);
  s.holding = s.object_body >= 0;
  s.set_object_mass(s.holding);
  s.tau.setZero();
  mj_forward(s.m, s.d);
  s.update_mocap();
  s.sensed = false;
}

const Dynamics& PandaSim::sense() noexcept {
  Impl& s = *impl_;
  mj_step1(s.m, s.d);
  Joints g_all = Joints::Zero();
  for (const int b : s.robot_bodies) s.add_gravity(b, g_all);
  Joints g_object = Joints::Zero();
  if (s.holding && s.object_body >= 0) s.add_gravity(s.object_body, g_object);
  for (int i = 0; i < 7; ++i) s.dyn.coriolis(i) = s.d->qfrc_bias[i] - g_all(i) - g_object(i);
  s.dyn.gravity = s.compensate_object ? Joints(g_all + g_object) : g_all;
  mj_fullM(s.m, s.full_mass.data(), s.d->qM);  // row-major; M is symmetric
  s.dyn.mass = Eigen::Map<const Eigen::Matrix<double, 7, 7, Eigen::RowMajor>>(s.full_mass.data());
  s.update_mocap();
  s.sensed = true;
  return s.dyn;
}

bool PandaSim::actuate(const Joints& tau) noexcept {
  Impl& s = *impl_;
  if (!s.sensed) (void)sense();
  const double step = s.m->opt.timestep;
  bool clamped = false;
  for (int i = 0; i < 7; ++i) {
    const double max_change = s.limits.dtau_max(i) * step;
    const double t = std::isfinite(tau(i)) ? tau(i) : 0.0;
    s.tau(i) = s.tau(i) + std::clamp(t - s.tau(i), -max_change, max_change);
    const double total = s.tau(i) + s.dyn.gravity(i);
    const double lim = s.limits.tau_max(i);
    if (total > lim || total < -lim) clamped = true;
    s.d->ctrl[i] = std::clamp(total, -lim, lim);
  }
  mj_step2(s.m, s.d);
  s.sensed = false;
  return clamped;
}

double PandaSim::time() const noexcept { return impl_->d->time; }

Joints PandaSim::q() const noexcept { return Eigen::Map<const Joints>(impl_->d->qpos); }

Joints PandaSim::dq() const noexcept { return Eigen::Map<const Joints>(impl_->d->qvel); }

const Joints& PandaSim::tau() const noexcept { return impl_->tau; }

Isometry3d PandaSim::flange_pose() const noexcept {
  const Impl& s = *impl_;
  return pose_of(s.d->xpos + 3 * s.flange_body, s.d->xmat + 9 * s.flange_body);
}

Isometry3d PandaSim::tcp_pose() const noexcept {
  const Impl& s = *impl_;
  return pose_of(s.d->site_xpos + 3 * s.tcp_site, s.d->site_xmat + 9 * s.tcp_site);
}

Isometry3d PandaSim::object_pose() const noexcept {
  const Impl& s = *impl_;
  if (s.object_body < 0) return Isometry3d::Identity();
  return s.holding ? s.held_object_pose() : s.released_object;
}

void PandaSim::release() noexcept {
  Impl& s = *impl_;
  if (!s.holding) return;
  s.released_object = s.held_object_pose();
  s.holding = false;
  s.set_object_mass(false);
}

bool PandaSim::grasp() noexcept {
  Impl& s = *impl_;
  if (s.holding || s.object_body < 0) return s.holding;
  const Isometry3d here = s.held_object_pose();
  if (position_error(here, s.released_object) <= 0.01 &&
      rotation_error(here, s.released_object) <= 5.0 * kPi<double> / 180.0) {
    s.holding = true;
    s.set_object_mass(true);
  }
  return s.holding;
}

bool PandaSim::holding() const noexcept { return impl_->holding; }

long PandaSim::warnings() const noexcept {
  long n = 0;
  for (const mjWarningStat& w : impl_->d->warning) n += w.number;
  return n;
}

const ModelOptions& PandaSim::options() const noexcept { return impl_->options; }

const std::string& PandaSim::mjcf() const noexcept { return impl_->mjcf; }

}  // namespace ergohand::panda::sim
