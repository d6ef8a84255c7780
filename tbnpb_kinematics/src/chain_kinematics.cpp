#include "tbnpb_kinematics/chain_kinematics.h"

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "tbnpb_kinematics/tree_kinematics.h"
#include "urdf_model.h"

namespace tbnpb_kinematics {

// KDL's solvers keep scratch and are not const: one set per object, behind a lock, so that a
// const ChainKinematics may be shared between threads as the hand-written chains could.
struct ChainKinematics::Solvers {
  explicit Solvers(const KDL::Chain& c)
      : chain(c), fk(chain), jac(chain), q(chain.getNrOfJoints()), j(chain.getNrOfJoints()) {}
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::JntArray q;
  KDL::Jacobian j;
  std::mutex mutex;
};

ChainKinematics::ChainKinematics(const std::string& urdf_xml, const std::string& base_frame,
                                 const std::string& tip_frame, const std::vector<std::string>& joints)
    : base_(base_frame), tip_(tip_frame), joint_names_(joints) {
  KDL::Tree tree;
  const urdf::ModelInterfaceSharedPtr model = parseUrdf(urdf_xml, tree);
  if (!model->getLink(base_frame)) throw std::runtime_error("the URDF has no link " + base_frame);
  if (!model->getLink(tip_frame)) throw std::runtime_error("the URDF has no link " + tip_frame);
  KDL::Chain chain;
  // KDL also builds chains that go up the tree and down again; a chain of the method goes down.
  bool below = false;
  for (urdf::LinkConstSharedPtr l = model->getLink(tip_frame); l && !below; l = l->getParent()) {
    below = l->name == base_frame;
  }
  if (!below || !tree.getChain(base_frame, tip_frame, chain)) {
    throw std::runtime_error(base_frame + " is not above " + tip_frame);
  }
  lower_.assign(joints.size(), -std::numeric_limits<double>::infinity());
  upper_.assign(joints.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> found(joints.size(), false);
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Joint& kj = chain.getSegment(s).getJoint();
    if (kj.getType() == KDL::Joint::None) continue;
    const urdf::JointConstSharedPtr uj = model->getJoint(kj.getName());
    if (!uj) throw std::runtime_error("no joint " + kj.getName() + " in the URDF");
    const auto it = std::find(joints.begin(), joints.end(), uj->name);
    if (it == joints.end()) {
      u_of_chain_joint_.push_back(-1);
      held_names_.push_back(uj->name);
    } else {
      const size_t i = static_cast<size_t>(it - joints.begin());
      u_of_chain_joint_.push_back(static_cast<int>(i));
      found[i] = true;
      if (uj->type != urdf::Joint::CONTINUOUS && uj->limits) {
        lower_[i] = uj->limits->lower;
        upper_[i] = uj->limits->upper;
      }
    }
  }
  held_.assign(u_of_chain_joint_.size(), 0.0);
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!found[i]) {
      throw std::runtime_error("joint " + joints[i] + " is not on the chain " + base_frame + " -> " + tip_frame);
    }
  }
  solvers_ = std::make_unique<Solvers>(chain);
}

ChainKinematics::ChainKinematics(const ChainKinematics& o)
    : base_(o.base_),
      tip_(o.tip_),
      joint_names_(o.joint_names_),
      held_names_(o.held_names_),
      lower_(o.lower_),
      upper_(o.upper_),
      u_of_chain_joint_(o.u_of_chain_joint_),
      held_(o.held_),
      solvers_(std::make_unique<Solvers>(o.solvers_->chain)) {}

ChainKinematics& ChainKinematics::operator=(const ChainKinematics& o) {
  if (this != &o) {
    ChainKinematics copy(o);
    *this = std::move(copy);
  }
  return *this;
}

ChainKinematics::ChainKinematics(ChainKinematics&& o) noexcept = default;
ChainKinematics& ChainKinematics::operator=(ChainKinematics&& o) noexcept = default;
ChainKinematics::~ChainKinematics() = default;

bool ChainKinematics::setHeldJoint(const std::string& name, double position) {
  size_t held = 0;
  for (size_t k = 0; k < u_of_chain_joint_.size(); ++k) {
    if (u_of_chain_joint_[k] >= 0) continue;
    if (held_names_[held++] == name) {
      held_[k] = position;
      return true;
    }
  }
  return false;
}

void ChainKinematics::check(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  if (u.size() != dimU()) {
    throw std::invalid_argument("u has " + std::to_string(u.size()) + " values for the " + std::to_string(dimU()) +
                                " joints of the chain " + base_ + " -> " + tip_);
  }
}

Eigen::Isometry3d ChainKinematics::pose(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  check(u);
  std::lock_guard<std::mutex> lock(solvers_->mutex);
  for (size_t k = 0; k < u_of_chain_joint_.size(); ++k) {
    solvers_->q(k) = u_of_chain_joint_[k] >= 0 ? u[u_of_chain_joint_[k]] : held_[k];
  }
  KDL::Frame f;
  if (solvers_->fk.JntToCart(solvers_->q, f) < 0) throw std::runtime_error("KDL's forward kinematics failed");
  return toEigen(f);
}

Eigen::Isometry3d ChainKinematics::pose(const Eigen::Ref<const Eigen::VectorXd>& u,
                                        Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian) const {
  check(u);
  if (jacobian.cols() != dimU()) throw std::invalid_argument("the Jacobian needs one column per joint of u");
  std::lock_guard<std::mutex> lock(solvers_->mutex);
  for (size_t k = 0; k < u_of_chain_joint_.size(); ++k) {
    solvers_->q(k) = u_of_chain_joint_[k] >= 0 ? u[u_of_chain_joint_[k]] : held_[k];
  }
  KDL::Frame f;
  if (solvers_->fk.JntToCart(solvers_->q, f) < 0 || solvers_->jac.JntToJac(solvers_->q, solvers_->j) < 0) {
    throw std::runtime_error("KDL's kinematics failed");
  }
  for (size_t k = 0; k < u_of_chain_joint_.size(); ++k) {
    if (u_of_chain_joint_[k] >= 0) jacobian.col(u_of_chain_joint_[k]) = solvers_->j.data.col(static_cast<int>(k));
  }
  return toEigen(f);
}

}  // namespace tbnpb_kinematics
