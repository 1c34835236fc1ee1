#pragma once
// TrapWatch: whether the merged costmap has marked a scenario's trap (the
// culdesac's U of bales), for `farsight sim-test`'s culdesac_detected_m.
//
// The trap's walls are the cells around the trap region (grown by 1.5 m)
// that the world's truth makes lethal, binned by their bearing from the
// trap's centre into sectors of kSectorDeg; a sector is marked when one of
// its wall cells is high or lethal in the costmap. "Fully marked" = the
// walls are marked without a gap a robot could take: no two neighbouring
// sectors that hold wall cells are both unmarked (one sector is 0.26-0.52 m
// of the culdesac's walls, 3-6 m from its centre: narrower than the robot;
// a 1.4 m gap in the back wall is five). (A share of
// the wall cells themselves asked for the walls' whole footprint, which a
// camera in front of a 1.5 m-thick bale never sees; only stereo points
// smeared metres deep had covered it.)
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/bus/messages.hpp"
#include "common/grid/cell_index.hpp"
#include "services/sim/core/scenario.hpp"
#include "services/sim/core/world.hpp"

namespace farsight::cli {

class TrapWatch {
 public:
  static constexpr double kSectorDeg = 5.0;  // 0.44 m of wall 5 m from the centre: narrower than the robot

  // resolution_m: the wall cells' grid (the map's).
  TrapWatch(const sim::Scenario& scenario, const sim::World& world, double resolution_m);

  bool active() const { return trap_.has_value() && !walls_.empty(); }  // the scenario has a trap with walls
  bool contains(const Eigen::Vector2d& p_map) const { return trap_ && trap_->contains(p_map); }
  double distance(const Eigen::Vector2d& p_map) const;  // to the trap region, 0 inside

  // How the costmap (Nav2 values) marks the walls, from one pass over their cells.
  struct Marking {
    double share = 0.0;          // of the walls' sectors with a cell marked high or lethal
    int widest_gap_sectors = 0;  // the most neighbouring wall sectors in a row that are unmarked
    // One character per sector from bearing 0 (the trap centre's -x side,
    // counter-clockwise): '-' no wall cells, '.' unmarked, '#' marked.
    std::string sectors;
    bool fully = false;  // marked without a gap a robot could take (widest gap <= 1 sector)
  };
  Marking marking(const msg::Costmap& map) const;

  double markedShare(const msg::Costmap& map) const { return marking(map).share; }
  int widestGapSectors(const msg::Costmap& map) const { return marking(map).widest_gap_sectors; }
  bool fullyMarked(const msg::Costmap& map) const { return marking(map).fully; }
  std::string sectorPattern(const msg::Costmap& map) const { return marking(map).sectors; }

 private:
  // Per sector: -1 no wall cells, 0 unmarked, 1 marked.
  std::vector<int> sectorStates(const msg::Costmap& map) const;
  struct WallCell {
    grid::CellIndex cell;
    int sector;
  };
  double res_;
  std::optional<sim::Shape> trap_;
  std::vector<WallCell> walls_;
};

}  // namespace farsight::cli
