#pragma once
// installNeighbors<NN>(planner): puts a NearestNeighbors structure NN<Motion*> into an OMPL
// planner before its setup(), for the planners whose setup() keeps a structure already there
// (RRT*, Informed RRT*, RRT#, RRTX, LBT-RRT, SST and its witnesses, FMT*). Unlike the planners'
// own setNearestNeighbors<NN>() it calls neither clear() nor setup(), which RRTX's and SST's
// dereference the problem definition in (a segfault before setProblemDefinition()), and it reaches
// FMT*, which has no such setter.
#include <memory>

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sst/SST.h>

namespace voxbench::planning {

namespace detail {

// A planner's protected structure, reached through a class derived from it (never constructed).
template <typename Planner>
struct NeighborsOf : Planner {
  using Element = typename Planner::Motion*;
  using Pointer = std::shared_ptr<ompl::NearestNeighbors<Element>>;
  static Pointer& nn(Planner& p) { return p.*(&NeighborsOf::nn_); }
  static Pointer& witnesses(Planner& p) requires requires { &NeighborsOf::witnesses_; }
  { return p.*(&NeighborsOf::witnesses_); }
};

template <template <typename> class NN, typename Planner>
void put(Planner& p) {
  using Of = NeighborsOf<Planner>;
  Of::nn(p) = std::make_shared<NN<typename Of::Element>>();
  if constexpr (requires { Of::witnesses(p); })
    Of::witnesses(p) = std::make_shared<NN<typename Of::Element>>();
}

}  // namespace detail

/// Installs NN in `planner` (see above) and returns true, or returns false for another planner.
/// Call it before the planner's setup().
template <template <typename> class NN>
bool installNeighbors(ompl::base::Planner& planner) {
  namespace og = ompl::geometric;
  if (auto* p = dynamic_cast<og::RRTstar*>(&planner)) {  // and InformedRRTstar
    detail::put<NN>(*p);
  } else if (auto* x = dynamic_cast<og::RRTXstatic*>(&planner)) {  // and RRTsharp
    detail::put<NN>(*x);
  } else if (auto* l = dynamic_cast<og::LBTRRT*>(&planner)) {
    detail::put<NN>(*l);
  } else if (auto* s = dynamic_cast<og::SST*>(&planner)) {
    detail::put<NN>(*s);
  } else if (auto* f = dynamic_cast<og::FMT*>(&planner)) {
    detail::put<NN>(*f);
  } else {
    return false;
  }
  return true;
}

}  // namespace voxbench::planning
