#pragma once
// The engine's public interface in one include.
#include "sphbim/convergence.hpp"
#include "sphbim/discretization.hpp"
#include "sphbim/evaluator.hpp"
#include "sphbim/field.hpp"
#include "sphbim/kernel.hpp"
#include "sphbim/mesh_wall.hpp"
#include "sphbim/polygon_wall.hpp"
#include "sphbim/result.hpp"
#include "sphbim/scene.hpp"
#include "sphbim/table1.hpp"
#include "sphbim/types.hpp"
#include "sphbim/wall.hpp"
