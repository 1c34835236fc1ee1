#include "services/planner/dds/planner_service.hpp"

int main(int argc, char** argv) {
  farsight::planner::PlannerService service;
  return farsight::runtime::runService(
      argc, argv, {"farsight-planner", "Plans on the global costmap (D* Lite or A*) and drives the robot to the goal"},
      service);
}
