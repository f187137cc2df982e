#!/usr/bin/env python3
"""Reads a .vtp file with VTK's own XML reader (python3-vtk9) and prints what a test checks.

Usage: read_vtp.py FILE. Prints one JSON object: the counts of points, vertex cells and
triangles, the number of points of each role, the positions of each role, the face points'
normals and weights, and the triangles' point indices. Exit status 1 when VTK cannot read it.
"""
import json
import sys

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

reader = vtkXMLPolyDataReader()
reader.SetFileName(sys.argv[1])
reader.Update()
if reader.GetErrorCode() != 0 or reader.GetOutput().GetNumberOfPoints() == 0:
    sys.exit(f"VTK could not read {sys.argv[1]}")
data = reader.GetOutput()
points = vtk_to_numpy(data.GetPoints().GetData())
role = vtk_to_numpy(data.GetPointData().GetArray("role"))
normal = vtk_to_numpy(data.GetPointData().GetArray("normal"))
weight = vtk_to_numpy(data.GetPointData().GetArray("weight"))
cell_role = vtk_to_numpy(data.GetCellData().GetArray("role"))
polys = vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3)
out = {
    "points": int(data.GetNumberOfPoints()),
    "verts": int(data.GetNumberOfVerts()),
    "polys": int(data.GetNumberOfPolys()),
    "cells_of_role": {str(r): int((cell_role == r).sum()) for r in range(5)},
    "positions": {str(r): points[role == r].tolist() for r in range(5)},
    "face_normals": normal[role == 1].tolist(),
    "face_weights": weight[role == 1].tolist(),
    "triangles": polys.tolist(),
}
print(json.dumps(out))
