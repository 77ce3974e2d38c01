// Explicit instantiations of the default-size map templates: compiles the headers with the core
// warning set (-Wconversion etc.) and gives the pipeline one shared copy.
#include "irbl/map/astar_planner.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/map/local_map.hpp"
#include "irbl/map/replanner.hpp"
#include "irbl/map/voxel_travel_world.hpp"
#include "irbl/map/waypoint.hpp"

namespace irbl::map {

using DefaultLocalMap = LocalMap<>;
using DefaultGlobalMap = GlobalMap<>;

template class LocalMap<>;
template class GlobalMap<>;
template class AStarPlanner<>;
template class Replanner<>;
template class VoxelTravelWorld<DefaultGlobalMap>;
template class VoxelTravelWorld<DefaultLocalMap>;

template QueryResult DefaultLocalMap::query_occupied<cap::kMaxObstaclePoints>(
    const Vec3&, double, StaticVector<Vec3, cap::kMaxObstaclePoints>&) const;
template QueryResult DefaultLocalMap::query_occupied<cap::kMaxObstacleQueryPoints>(
    const Vec3&, double, StaticVector<Vec3, cap::kMaxObstacleQueryPoints>&) const;
template QueryResult DefaultLocalMap::query_occupied_box<cap::kMaxObstaclePoints>(
    const Vec3&, const Vec3&, StaticVector<Vec3, cap::kMaxObstaclePoints>&) const;
template AccumulateStats DefaultGlobalMap::accumulate<cap::kLocalMapCellsX, cap::kLocalMapCellsY, cap::kLocalMapCellsZ>(
    const DefaultLocalMap&);
template PlanResult AStarPlanner<>::plan<DefaultGlobalMap, cap::kMaxPathPoints>(
    const Vec3&, const Vec3&, const DefaultGlobalMap&, const PlannerConfig&, StaticVector<Vec3, cap::kMaxPathPoints>&);
template ReplanOutcome Replanner<>::update<DefaultGlobalMap>(double, const Vec3&, const Vec3&, const DefaultGlobalMap&);
template WaypointResult select_waypoint<DefaultGlobalMap>(std::span<const Vec3>, const Vec3&, const WaypointConfig&,
                                                          const DefaultGlobalMap&);

}  // namespace irbl::map
