"""The world model: cost maps, grids, moving obstacles, the road network, map readers."""

from .costmap import DANGEROUS, FREE, LETHAL, CostMap
from .grid import GridGraph
from .inflation import Box, Circle, Footprint, Polygon, distance_transform, inflate, obstacle_map
from .movingai import MapFormatError, MovingAIMap, Scenario, read_map, read_scen
from .tracks import Lane, Prediction, Track, predict

__all__ = ["DANGEROUS", "FREE", "LETHAL", "CostMap", "GridGraph", "MapFormatError",
           "MovingAIMap", "Scenario", "read_map", "read_scen", "Box", "Circle", "Footprint",
           "Polygon", "distance_transform", "inflate", "obstacle_map", "Lane", "Prediction",
           "Track", "predict"]
