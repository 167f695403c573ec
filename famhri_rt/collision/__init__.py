"""Collision: capsule proxies of the Panda, FCL distances for dampers, swept checks."""

from famhri_rt.collision.capsule import Capsule, fit_capsule
from famhri_rt.collision.distances import DistanceField, Witness, minimum_distance
from famhri_rt.collision.errors import CollisionModelError
from famhri_rt.collision.obstacles import Obstacle, object_obstacle, scene_obstacles, table_obstacle
from famhri_rt.collision.proxies import LinkProxy, panda_proxies

__all__ = ["Capsule", "CollisionModelError", "DistanceField", "LinkProxy", "Obstacle", "Witness", "fit_capsule",
           "minimum_distance", "object_obstacle", "panda_proxies", "scene_obstacles", "table_obstacle"]
