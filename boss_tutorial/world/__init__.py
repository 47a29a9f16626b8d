"""The world model: cost maps, grids, moving obstacles, the road network, map readers."""

from .costmap import DANGEROUS, FREE, LETHAL, CostMap
from .grid import GridGraph
from .inflation import Box, Circle, Footprint, Polygon, distance_transform, inflate, obstacle_map
from .movingai import MapFormatError, MovingAIMap, Scenario, read_map, read_scen
from .mprim import MotionPrimitive, MprimFormatError, MprimSet, read_mprim, write_mprim
from .mdf import Mission, load_mission, read_mdf
from .rndf import RNDFFormatError, RoadNetwork, load_course, read_rndf
from .tracks import Lane, Prediction, Track, predict

__all__ = ["DANGEROUS", "FREE", "LETHAL", "CostMap", "GridGraph", "MapFormatError",
           "MovingAIMap", "Scenario", "read_map", "read_scen", "Box", "Circle", "Footprint",
           "Polygon", "distance_transform", "inflate", "obstacle_map", "Lane", "Prediction",
           "Track", "predict", "Mission", "RNDFFormatError", "RoadNetwork", "load_course",
           "load_mission", "read_mdf", "read_rndf", "MotionPrimitive", "MprimFormatError",
           "MprimSet", "read_mprim", "write_mprim"]
