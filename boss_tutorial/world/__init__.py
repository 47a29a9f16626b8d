"""The world model: cost maps, grids, moving obstacles, the road network, map readers."""

from .costmap import DANGEROUS, FREE, LETHAL, CostMap
from .grid import GridGraph
from .movingai import MapFormatError, MovingAIMap, Scenario, read_map, read_scen

__all__ = ["DANGEROUS", "FREE", "LETHAL", "CostMap", "GridGraph", "MapFormatError",
           "MovingAIMap", "Scenario", "read_map", "read_scen"]
