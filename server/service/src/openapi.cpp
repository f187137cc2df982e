#include "service/api.hpp"

namespace sphbim::service {

namespace {

// The OpenAPI 3.1 document: a JSON Schema (2020-12) for every request and response body. Tests
// check that its operations are exactly the routes the server registers (Api::routes), that
// every endpoint's real answers match its schemas (tests/service/contract_test.cpp, with Ajv),
// and scripts/check-openapi lints it as served with @redocly/cli's recommended rules.
constexpr const char* kOpenApi = R"json({
  "openapi": "3.1.0",
  "info": {
    "title": "sphbim sweep service",
    "version": "1",
    "description": "Parameter sweeps of SPH-BIM gradient scenes, computed by worker threads and stored in SQLite. Every request and response body has a schema here; a contract test checks the server's real answers against them. Errors are application/problem+json (RFC 9457) with a `field` naming the offending input. With a token, every request but GET /healthz needs `Authorization: Bearer TOKEN`. Numbers the engine could not compute (NaN) are null."
  },
  "servers": [{"url": "/", "description": "The server that serves this document."}],
  "tags": [
    {"name": "service", "description": "Liveness and this document."},
    {"name": "sweeps", "description": "Submit, follow, cancel, retry and delete sweeps."},
    {"name": "results", "description": "Per-point state, the results table and the report."}
  ],
  "components": {
    "securitySchemes": {"bearer": {"type": "http", "scheme": "bearer"}},
    "parameters": {
      "id": {"name": "id", "in": "path", "required": true, "description": "The sweep id.", "schema": {"type": "integer", "minimum": 1}},
      "cursor": {"name": "cursor", "in": "query", "schema": {"type": "string", "pattern": "^[0-9]+$"}, "description": "Opaque cursor: the next_cursor of the previous page."},
      "limit": {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1}, "description": "Items per page (the server caps it)."}
    },
    "headers": {
      "WWW-Authenticate": {"description": "Bearer", "schema": {"type": "string"}},
      "Retry-After": {"description": "Seconds to wait before retrying.", "schema": {"type": "integer"}}
    },
    "schemas": {
      "Problem": {
        "description": "RFC 9457 problem details.",
        "type": "object", "additionalProperties": false,
        "required": ["type", "title", "status", "detail"],
        "properties": {
          "type": {"type": "string", "pattern": "^urn:sphbim:problem:[a-z-]+$", "examples": ["urn:sphbim:problem:invalid-sweep"]},
          "title": {"type": "string"},
          "status": {"type": "integer", "minimum": 400, "maximum": 599},
          "detail": {"type": "string"},
          "field": {"type": "string", "description": "The offending input: a body key (dotted, with [i] for array items), a query parameter or a header; empty for a body that is not a JSON document."}
        }
      },
      "NumberOrNull": {"description": "A number, or null where it is missing or undefined (NaN).", "type": ["number", "null"]},
      "NumberOrNullArray": {"type": "array", "items": {"$ref": "#/components/schemas/NumberOrNull"}},
      "Positions": {"description": "Positions into point_table.", "type": "array", "items": {"type": "integer", "minimum": 0}},
      "Hash": {"description": "SHA-256 (hex) of the point's canonical scene and the engine version.", "type": "string", "pattern": "^[0-9a-f]{64}$"},
      "Cursor": {"description": "The cursor of the next page; null on the last page.", "type": ["string", "null"], "pattern": "^[0-9]+$"},
      "AxisKeys": {"type": "array", "items": {"type": "string"}},
      "Parameters": {"description": "The point's axis values by axis key, as the spec gave them.", "type": "object", "additionalProperties": true},
      "Vector": {"description": "2 numbers in 2D, 3 in 3D.", "type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 3},
      "Point2": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "ScalarField": {
        "type": "object", "additionalProperties": false,
        "properties": {
          "type": {"type": "string", "enum": ["affine", "quadratic", "sine", "exponential"]},
          "c": {"type": "number"}, "g": {"$ref": "#/components/schemas/Vector"},
          "H": {"type": "array", "items": {"$ref": "#/components/schemas/Vector"}},
          "A": {"type": "number"}, "k": {"$ref": "#/components/schemas/Vector"}, "p": {"type": "number"}
        }
      },
      "Field": {
        "description": "A scalar field (the gradient), or {\"type\": \"vector\", \"x\", \"y\"} for the divergence.",
        "type": "object", "additionalProperties": false,
        "properties": {
          "type": {"type": "string", "enum": ["affine", "quadratic", "sine", "exponential", "vector"]},
          "c": {"type": "number"}, "g": {"$ref": "#/components/schemas/Vector"},
          "H": {"type": "array", "items": {"$ref": "#/components/schemas/Vector"}},
          "A": {"type": "number"}, "k": {"$ref": "#/components/schemas/Vector"}, "p": {"type": "number"},
          "x": {"$ref": "#/components/schemas/ScalarField"}, "y": {"$ref": "#/components/schemas/ScalarField"}
        }
      },
      "Scene": {
        "description": "A scene (README, Scene keys); every key is optional and has a default.",
        "type": "object", "additionalProperties": false,
        "properties": {
          "dimension": {"type": "integer", "minimum": 2, "maximum": 3},
          "kernel": {"type": "object", "additionalProperties": false, "properties": {
            "type": {"type": "string", "enum": ["wendland_c2", "wendland_c4", "wendland_c6"]}, "R": {"type": "number"}}},
          "wall": {"type": "object", "additionalProperties": false, "properties": {
            "type": {"type": "string", "enum": ["plane", "polygon"]},
            "vertices": {"type": "array", "items": {"$ref": "#/components/schemas/Point2"}},
            "closed": {"type": "boolean"},
            "fluid": {"type": "string", "enum": ["inside", "outside"]}}},
          "quantity": {"type": "string", "enum": ["gradient", "divergence"]},
          "field": {"$ref": "#/components/schemas/Field"},
          "particles": {"type": "object", "additionalProperties": false, "properties": {
            "R_over_dx": {"type": "number"},
            "offset": {"$ref": "#/components/schemas/Vector"},
            "disorder": {"type": "object", "additionalProperties": false, "properties": {
              "sigma": {"type": "number"},
              "relative_to": {"type": "string", "enum": ["R", "dx"]},
              "seed": {"type": "integer", "minimum": 0},
              "realizations": {"type": "integer", "minimum": 1}}}}},
          "faces": {"type": "object", "additionalProperties": false, "properties": {
            "R_over_dl": {"type": "number"}, "offset": {"type": "number"},
            "points_per_face": {"type": "integer", "minimum": 1}}},
          "operator": {"type": "string", "enum": ["plain", "difference", "symmetric"]},
          "probes": {"type": "object", "additionalProperties": false, "properties": {
            "d_over_R": {"type": "array", "items": {"type": "number"}, "minItems": 1},
            "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point2"}, "minItems": 1},
            "segment": {"type": "object", "additionalProperties": false, "required": ["from", "to", "count"], "properties": {
              "from": {"$ref": "#/components/schemas/Point2"}, "to": {"$ref": "#/components/schemas/Point2"},
              "count": {"type": "integer", "minimum": 1}}},
            "direction": {"$ref": "#/components/schemas/Vector"}}},
          "origin_along_wall": {"type": "number"},
          "outputs": {"type": "array", "minItems": 1, "uniqueItems": true,
            "items": {"type": "string", "enum": ["terms", "E_dx", "E_dl", "E_discr", "E_smooth"]}}
        }
      },
      "CanonicalScene": {"type": "object", 
        "description": "A scene with every key, as the server writes it.",
        "allOf": [{"$ref": "#/components/schemas/Scene"}],
        "required": ["dimension", "kernel", "wall", "field", "particles", "faces", "operator", "probes", "origin_along_wall", "outputs"]
      },
      "Progression": {
        "type": "object", "additionalProperties": false, "required": ["start", "stop", "count"],
        "properties": {"start": {"type": "number"}, "stop": {"type": "number"}, "count": {"type": "integer", "minimum": 1}}
      },
      "Axis": {
        "description": "A dotted scene key and exactly one generator of its values.",
        "type": "object", "additionalProperties": false, "required": ["key"],
        "properties": {
          "key": {"type": "string", "pattern": "^[^.]+(\\.[^.]+)*$", "examples": ["particles.R_over_dx"]},
          "list": {"type": "array", "minItems": 1},
          "linspace": {"$ref": "#/components/schemas/Progression"},
          "logspace": {"$ref": "#/components/schemas/Progression"},
          "geometric": {
            "description": "start * ratio^k for k = 0 .. count-1.",
            "type": "object", "additionalProperties": false, "required": ["start", "ratio", "count"],
            "properties": {"start": {"type": "number"}, "ratio": {"type": "number"}, "count": {"type": "integer", "minimum": 1}}
          }
        },
        "oneOf": [{"required": ["list"]}, {"required": ["linspace"]}, {"required": ["logspace"]}, {"required": ["geometric"]}]
      },
      "SweepSpec": {
        "type": "object", "additionalProperties": false,
        "properties": {
          "base": {"$ref": "#/components/schemas/Scene"},
          "combine": {"type": "string", "enum": ["product", "zip"]},
          "axes": {"type": "array", "items": {"$ref": "#/components/schemas/Axis"}},
          "force": {"type": "boolean", "description": "Recompute points that already have a result."}
        }
      },
      "Counts": {
        "description": "Points per state; they sum to total.",
        "type": "object", "additionalProperties": false,
        "required": ["queued", "running", "done", "failed", "cancelled"],
        "properties": {
          "queued": {"type": "integer", "minimum": 0}, "running": {"type": "integer", "minimum": 0},
          "done": {"type": "integer", "minimum": 0}, "failed": {"type": "integer", "minimum": 0},
          "cancelled": {"type": "integer", "minimum": 0}
        }
      },
      "SweepState": {"type": "string", "enum": ["pending", "running", "done", "failed", "cancelled"]},
      "PointState": {"type": "string", "enum": ["queued", "running", "done", "failed", "cancelled"]},
      "SweepStatusFields": {
        "description": "The members of a sweep status (SweepStatus closes the set).",
        "type": "object",
        "required": ["id", "state", "created_at", "engine_version", "axis_keys", "force", "cancel_requested", "total", "counts", "reused", "progress", "points_per_second", "eta_seconds", "links"],
        "properties": {
          "id": {"type": "integer", "minimum": 1},
          "state": {"$ref": "#/components/schemas/SweepState"},
          "created_at": {"type": "string", "format": "date-time"},
          "engine_version": {"type": "string"},
          "axis_keys": {"$ref": "#/components/schemas/AxisKeys"},
          "force": {"type": "boolean"},
          "cancel_requested": {"type": "boolean"},
          "total": {"type": "integer", "minimum": 0},
          "counts": {"$ref": "#/components/schemas/Counts"},
          "reused": {"type": "integer", "minimum": 0, "description": "Done points whose result came from an earlier computation."},
          "progress": {"type": "number", "minimum": 0, "maximum": 1},
          "points_per_second": {"type": ["number", "null"], "minimum": 0},
          "eta_seconds": {"type": ["number", "null"], "minimum": 0, "description": "0 once the sweep is terminal; null while no rate is known."},
          "links": {
            "type": "object", "additionalProperties": false, "required": ["self", "points", "results"],
            "properties": {"self": {"type": "string"}, "points": {"type": "string"}, "results": {"type": "string"}}
          }
        }
      },
      "SweepStatus": {"type": "object", "allOf": [{"$ref": "#/components/schemas/SweepStatusFields"}], "unevaluatedProperties": false},
      "CancelledSweep": {"type": "object", 
        "allOf": [{"$ref": "#/components/schemas/SweepStatusFields"}],
        "required": ["cancelled_now"],
        "properties": {"cancelled_now": {"type": "integer", "minimum": 0, "description": "Queued points this request cancelled."}},
        "unevaluatedProperties": false
      },
      "RetriedSweep": {"type": "object", 
        "allOf": [{"$ref": "#/components/schemas/SweepStatusFields"}],
        "required": ["requeued"],
        "properties": {"requeued": {"type": "integer", "minimum": 0, "description": "Failed and cancelled points this request put back in the queue."}},
        "unevaluatedProperties": false
      },
      "SweepPage": {
        "type": "object", "additionalProperties": false, "required": ["items", "next_cursor"],
        "properties": {
          "items": {"type": "array", "items": {"$ref": "#/components/schemas/SweepStatus"}},
          "next_cursor": {"$ref": "#/components/schemas/Cursor"}
        }
      },
      "PointSample": {
        "type": "object", "additionalProperties": false, "required": ["index", "hash", "parameters"],
        "properties": {
          "index": {"type": "integer", "minimum": 0},
          "hash": {"$ref": "#/components/schemas/Hash"},
          "parameters": {"$ref": "#/components/schemas/Parameters"}
        }
      },
      "Validation": {
        "type": "object", "additionalProperties": false,
        "required": ["valid", "point_count", "axis_keys", "force", "engine_version", "sample"],
        "properties": {
          "valid": {"const": true},
          "point_count": {"type": "integer", "minimum": 0},
          "axis_keys": {"$ref": "#/components/schemas/AxisKeys"},
          "force": {"type": "boolean"},
          "engine_version": {"type": "string"},
          "sample": {"type": "array", "description": "The first points.", "items": {"$ref": "#/components/schemas/PointSample"}}
        }
      },
      "Point": {
        "type": "object", "additionalProperties": false,
        "required": ["index", "hash", "parameters", "state", "attempts", "reused", "reason", "worker", "finished_at"],
        "properties": {
          "index": {"type": "integer", "minimum": 0},
          "hash": {"$ref": "#/components/schemas/Hash"},
          "parameters": {"$ref": "#/components/schemas/Parameters"},
          "state": {"$ref": "#/components/schemas/PointState"},
          "attempts": {"type": "integer", "minimum": 0},
          "reused": {"type": "boolean"},
          "reason": {"type": ["string", "null"], "description": "Why the point failed."},
          "worker": {"type": ["string", "null"]},
          "finished_at": {"type": ["string", "null"], "format": "date-time"}
        }
      },
      "PointsPage": {
        "type": "object", "additionalProperties": false, "required": ["items", "next_cursor"],
        "properties": {
          "items": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}},
          "next_cursor": {"$ref": "#/components/schemas/Cursor"}
        }
      },
      "ResultRow": {
        "description": "One probe of one done point, keyed by column name. The axis values are as the spec gave them; a result column is a number or null. Which result columns appear depends on the sweep's scenes (the statistics columns only with several realizations), so none of them is required.",
        "type": "object", "required": ["index", "hash"],
        "properties": {
          "index": {"type": "integer", "minimum": 0},
          "hash": {"$ref": "#/components/schemas/Hash"},
          "d_over_R": {"$ref": "#/components/schemas/NumberOrNull"},
          "position_x": {"$ref": "#/components/schemas/NumberOrNull"},
          "position_y": {"$ref": "#/components/schemas/NumberOrNull"},
          "position_z": {"$ref": "#/components/schemas/NumberOrNull"},
          "gamma": {"$ref": "#/components/schemas/NumberOrNull"},
          "fluid_exact": {"$ref": "#/components/schemas/NumberOrNull"},
          "fluid_discrete": {"$ref": "#/components/schemas/NumberOrNull"},
          "boundary_exact": {"$ref": "#/components/schemas/NumberOrNull"},
          "boundary_discrete": {"$ref": "#/components/schemas/NumberOrNull"},
          "particles": {"$ref": "#/components/schemas/NumberOrNull"},
          "runs": {"$ref": "#/components/schemas/NumberOrNull"},
          "faces": {"$ref": "#/components/schemas/NumberOrNull"},
          "fluid_seconds": {"$ref": "#/components/schemas/NumberOrNull"},
          "boundary_seconds": {"$ref": "#/components/schemas/NumberOrNull"},
          "realizations": {"$ref": "#/components/schemas/NumberOrNull"}
        },
        "patternProperties": {
          "^E_(dx|dl|discr|smooth)(_(std|rms|min|max|stderr))?$": {"$ref": "#/components/schemas/NumberOrNull"},
          "^(dimension|kernel|wall|quantity|field|operator|probes|origin_along_wall|outputs)(\\..+)?$|^(particles|faces)\\..+$": {"description": "An axis value (axis keys are scene keys)."}
        },
        "additionalProperties": false
      },
      "ResultsPage": {
        "type": "object", "additionalProperties": false, "required": ["columns", "items", "next_cursor"],
        "properties": {
          "columns": {
            "description": "index, hash, the axis keys, then the result columns; every item's keys are among them.",
            "type": "array", "minItems": 2, "uniqueItems": true,
            "prefixItems": [{"const": "index"}, {"const": "hash"}],
            "items": {"type": "string"}
          },
          "items": {"type": "array", "items": {"$ref": "#/components/schemas/ResultRow"}},
          "next_cursor": {"$ref": "#/components/schemas/Cursor"}
        }
      },
      "Measure": {"type": "string", "enum": ["bound", "wall", "max_probe", "disorder_rms"]},
      "PointRefFields": {
        "description": "A point of the report: where it is, its discretization, its cost and its errors (SweepRef closes the set).",
        "type": "object",
        "required": ["position", "index", "parameters", "R_over_dx", "R_over_dl", "seconds", "interactions", "wall", "max_probe", "bound", "disorder_rms"],
        "properties": {
          "position": {"type": "integer", "minimum": 0, "description": "Position into point_table."},
          "index": {"type": "integer", "minimum": 0, "description": "The sweep's point index."},
          "parameters": {"$ref": "#/components/schemas/Parameters"},
          "R_over_dx": {"$ref": "#/components/schemas/NumberOrNull"},
          "R_over_dl": {"$ref": "#/components/schemas/NumberOrNull"},
          "seconds": {"$ref": "#/components/schemas/NumberOrNull"},
          "interactions": {"$ref": "#/components/schemas/NumberOrNull"},
          "wall": {"$ref": "#/components/schemas/NumberOrNull"},
          "max_probe": {"$ref": "#/components/schemas/NumberOrNull"},
          "bound": {"$ref": "#/components/schemas/NumberOrNull"},
          "disorder_rms": {"$ref": "#/components/schemas/NumberOrNull"}
        }
      },
      "PointRef": {"type": "object", "allOf": [{"$ref": "#/components/schemas/PointRefFields"}], "unevaluatedProperties": false},
      "PointRefOrNull": {"anyOf": [{"$ref": "#/components/schemas/PointRef"}, {"type": "null"}]},
      "CostModel": {
        "type": "object", "additionalProperties": false,
        "required": ["seconds_per_particle", "seconds_per_run", "seconds_per_face", "seconds_constant", "samples"],
        "properties": {
          "seconds_per_particle": {"type": "number"},
          "seconds_per_run": {"type": ["number", "null"], "description": "null when the results do not count runs."},
          "seconds_per_face": {"type": "number"},
          "seconds_constant": {"type": "number"},
          "samples": {"type": "integer", "minimum": 0}
        }
      },
      "Failure": {
        "type": "object", "additionalProperties": false, "required": ["error"],
        "properties": {"error": {"type": "string"}}
      },
      "CostValidation": {
        "description": "The model fitted on some points and judged on the held-out others.",
        "type": "object", "additionalProperties": false,
        "required": ["split", "model", "training_points", "held_out_points", "max_relative_error", "median_relative_error", "bound", "within_bound", "held_out", "measured", "predicted"],
        "properties": {
          "split": {"type": "string"},
          "model": {"$ref": "#/components/schemas/CostModel"},
          "training_points": {"type": "integer", "minimum": 0},
          "held_out_points": {"type": "integer", "minimum": 0},
          "max_relative_error": {"$ref": "#/components/schemas/NumberOrNull"},
          "median_relative_error": {"$ref": "#/components/schemas/NumberOrNull"},
          "bound": {"type": "number"},
          "within_bound": {"type": "boolean"},
          "held_out": {"$ref": "#/components/schemas/Positions"},
          "measured": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "predicted": {"$ref": "#/components/schemas/NumberOrNullArray"}
        }
      },
      "CostModelSection": {
        "type": "object", "additionalProperties": false, "required": ["formula", "fit", "model"],
        "properties": {
          "formula": {"type": "string"},
          "fit": {"type": "string"},
          "model": {"anyOf": [{"$ref": "#/components/schemas/CostModel"}, {"type": "null"}]},
          "error": {"type": "string", "description": "Why there is no model."},
          "validation": {"oneOf": [{"$ref": "#/components/schemas/CostValidation"}, {"$ref": "#/components/schemas/Failure"}]}
        }
      },
      "ParetoFronts": {
        "description": "Per measure, the Pareto front against each cost.",
        "type": "object", "propertyNames": {"$ref": "#/components/schemas/Measure"},
        "additionalProperties": {
          "type": "object", "additionalProperties": false, "required": ["seconds", "interactions"],
          "properties": {"seconds": {"$ref": "#/components/schemas/Positions"}, "interactions": {"$ref": "#/components/schemas/Positions"}}
        }
      },
      "Cheapest": {
        "description": "The cheapest point meeting the target error, per measure and cost; `measure` is the one that answers (bound, unless the results lack E_dx or E_dl).",
        "type": "object", "additionalProperties": false, "required": ["target", "measure", "measure_label", "by_measure"],
        "properties": {
          "target": {"type": "number", "exclusiveMinimum": 0},
          "measure": {"$ref": "#/components/schemas/Measure"},
          "measure_label": {"type": "string"},
          "by_measure": {
            "type": "object", "propertyNames": {"$ref": "#/components/schemas/Measure"},
            "additionalProperties": {
              "type": "object", "additionalProperties": false, "required": ["seconds", "interactions", "met"],
              "properties": {
                "seconds": {"$ref": "#/components/schemas/PointRefOrNull"},
                "interactions": {"$ref": "#/components/schemas/PointRefOrNull"},
                "met": {"type": "boolean"},
                "message": {"type": "string", "description": "When no point meets the target."}
              }
            }
          }
        }
      },
      "Table1Match": {
        "description": "The points that differ only in R/dl, the Table I match of their R/dx and the faces wasted beyond it.",
        "type": "object", "additionalProperties": false,
        "required": ["R_over_dx", "parameters", "R_over_dl_match", "dl_over_dx_match", "swept_R_over_dl", "at_match", "wasted", "wasted_seconds"],
        "properties": {
          "R_over_dx": {"$ref": "#/components/schemas/NumberOrNull"},
          "parameters": {"$ref": "#/components/schemas/Parameters"},
          "R_over_dl_match": {"$ref": "#/components/schemas/NumberOrNull"},
          "dl_over_dx_match": {"$ref": "#/components/schemas/NumberOrNull"},
          "swept_R_over_dl": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "at_match": {"$ref": "#/components/schemas/PointRefOrNull"},
          "wasted": {"type": "array", "items": {
            "type": "object", "additionalProperties": false,
            "required": ["index", "R_over_dl", "extra_seconds", "below_resolution", "extra_interactions", "wall"],
            "properties": {
              "index": {"type": "integer", "minimum": 0},
              "R_over_dl": {"$ref": "#/components/schemas/NumberOrNull"},
              "extra_seconds": {"$ref": "#/components/schemas/NumberOrNull", "description": "null when the difference is below the timing resolution (or a time is missing)."},
              "below_resolution": {"type": "boolean", "description": "The two times differ by less than the timings resolve (5 % of the larger)."},
              "extra_interactions": {"$ref": "#/components/schemas/NumberOrNull"},
              "wall": {"$ref": "#/components/schemas/NumberOrNull"}
            }
          }},
          "wasted_seconds": {"type": "number"},
          "note": {"type": "string"}
        }
      },
      "Table1Row": {
        "type": "object", "additionalProperties": false,
        "required": ["R_over_dx", "paper_R_over_dl", "paper_dl_over_dx", "R_over_dl", "dl_over_dx"],
        "properties": {
          "R_over_dx": {"type": "number"},
          "paper_R_over_dl": {"type": ["number", "null"], "description": "null when the sweep is not on the paper's scene."},
          "paper_dl_over_dx": {"type": ["number", "null"]},
          "R_over_dl": {"$ref": "#/components/schemas/NumberOrNull"},
          "dl_over_dx": {"$ref": "#/components/schemas/NumberOrNull"},
          "faces_used": {"description": "A polygon wall: the faces each segment is tiled with at the solved R/dl.", "type": "array", "items": {
            "type": "object", "additionalProperties": false, "required": ["segment", "length_over_R", "faces", "R_over_dl_used"],
            "properties": {"segment": {"type": "integer", "minimum": 0}, "length_over_R": {"type": "number"}, "faces": {"type": "number", "minimum": 1}, "R_over_dl_used": {"type": "number"}}}},
          "failure": {"type": "string"}
        }
      },
      "PointTable": {
        "description": "One column per quantity, one entry per point with results; the error columns of measures no point has are left out.",
        "type": "object", "additionalProperties": false,
        "required": ["index", "R_over_dx", "R_over_dl", "particles", "faces", "runs", "seconds", "interactions"],
        "properties": {
          "index": {"type": "array", "items": {"type": "integer", "minimum": 0}},
          "R_over_dx": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "R_over_dl": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "particles": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "faces": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "runs": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "seconds": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "interactions": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "wall": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "max_probe": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "bound": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "disorder_rms": {"$ref": "#/components/schemas/NumberOrNullArray"}
        }
      },
      "Fig2": {"type": "object", 
        "description": "Fig. 2: the terms along the probes of one point, by increasing d/R.",
        "allOf": [{"$ref": "#/components/schemas/PointRefFields"}],
        "required": ["d_over_R", "fluid_exact", "fluid_discrete", "boundary_exact", "boundary_discrete", "total_exact", "total_discrete"],
        "properties": {
          "d_over_R": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "fluid_exact": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "fluid_discrete": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "boundary_exact": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "boundary_discrete": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "total_exact": {"$ref": "#/components/schemas/NumberOrNullArray"},
          "total_discrete": {"$ref": "#/components/schemas/NumberOrNullArray"}
        },
        "unevaluatedProperties": false
      },
      "OrderFields": {
        "description": "The members of an observed order (OrderSeriesDx and OrderSeriesDl add the abscissa).",
        "type": "object",
        "required": ["E", "order", "fit_range", "fit_values"],
        "properties": {
          "E": {"type": "array", "items": {"type": "number"}},
          "order": {"$ref": "#/components/schemas/NumberOrNull"},
          "fit_range": {"anyOf": [{"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}, {"type": "null"}]},
          "fit_values": {"type": "integer", "minimum": 0}
        }
      },
      "OrderSeriesDx": {"type": "object", 
        "description": "Fig. 3: E_dx at the wall against R/dx and its fitted order.",
        "allOf": [{"$ref": "#/components/schemas/OrderFields"}],
        "required": ["R_over_dx"],
        "properties": {
          "R_over_dx": {"type": "array", "items": {"type": "number"}},
          "fit_line": {
            "type": "object", "additionalProperties": false, "required": ["R_over_dx", "E"],
            "properties": {
              "R_over_dx": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
              "E": {"type": "array", "items": {"$ref": "#/components/schemas/NumberOrNull"}, "minItems": 2, "maxItems": 2}
            }
          }
        },
        "unevaluatedProperties": false
      },
      "OrderSeriesDl": {"type": "object", 
        "description": "Fig. 3: E_dl at the wall against R/dl and its fitted order.",
        "allOf": [{"$ref": "#/components/schemas/OrderFields"}],
        "required": ["R_over_dl"],
        "properties": {
          "R_over_dl": {"type": "array", "items": {"type": "number"}},
          "fit_line": {
            "type": "object", "additionalProperties": false, "required": ["R_over_dl", "E"],
            "properties": {
              "R_over_dl": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
              "E": {"type": "array", "items": {"$ref": "#/components/schemas/NumberOrNull"}, "minItems": 2, "maxItems": 2}
            }
          }
        },
        "unevaluatedProperties": false
      },
      "Curve": {
        "type": "object", "additionalProperties": false, "required": ["R_over_dx", "R_over_dl"],
        "properties": {"R_over_dx": {"type": "array", "items": {"type": "number"}}, "R_over_dl": {"type": "array", "items": {"type": "number"}}}
      },
      "Fig4": {
        "description": "Fig. 4: log10 |E_discr| at the wall over (R/dx, R/dl), with the Table I curves.",
        "type": "object", "additionalProperties": false,
        "required": ["R_over_dx", "R_over_dl", "log10_abs_E_discr", "table1_curve", "paper_table1"],
        "properties": {
          "R_over_dx": {"type": "array", "items": {"type": "number"}},
          "R_over_dl": {"type": "array", "items": {"type": "number"}},
          "log10_abs_E_discr": {"description": "Rows by R/dl, columns by R/dx.", "type": "array", "items": {"$ref": "#/components/schemas/NumberOrNullArray"}},
          "table1_curve": {"$ref": "#/components/schemas/Curve"},
          "paper_table1": {"anyOf": [{"$ref": "#/components/schemas/Curve"}, {"type": "null"}], "description": "The paper's Table I; null when the sweep is not on the paper's scene."}
        }
      },
      "Report": {
        "description": "What each discretization of the sweep costs, and the data of the paper's figures, from the done points so far (README, \"The report\").",
        "type": "object", "additionalProperties": false,
        "required": ["report_version", "source", "engine_version", "axis_keys", "points", "rows", "base_scene", "base_scene_known", "paper_scene", "wall_probe", "method", "measures", "cost_model", "pareto", "cheapest", "table1_matches", "table1", "point_table", "figures"],
        "properties": {
          "report_version": {"const": 1},
          "source": {"type": "string"},
          "engine_version": {"type": "string"},
          "axis_keys": {"$ref": "#/components/schemas/AxisKeys"},
          "points": {
            "type": "object", "additionalProperties": false, "required": ["with_results", "total"],
            "properties": {"with_results": {"type": "integer", "minimum": 0}, "total": {"type": "integer", "minimum": 0}}
          },
          "rows": {"type": "integer", "minimum": 0},
          "base_scene": {"$ref": "#/components/schemas/CanonicalScene"},
          "base_scene_known": {"type": "boolean"},
          "paper_scene": {"type": "boolean", "description": "The base scene is the paper's (planar wall, kernel, field, lattice): only then are the paper's Table I values given."},
          "wall_probe": {
            "description": "The probe at d/R = 0 that the wall measures, Fig. 3 and Fig. 4 read, named as it is.",
            "type": "object", "additionalProperties": false, "required": ["name", "position"],
            "properties": {"name": {"type": "string"}, "position": {"anyOf": [{"type": "array", "items": {"$ref": "#/components/schemas/NumberOrNull"}, "minItems": 2, "maxItems": 2}, {"type": "null"}]}}
          },
          "method": {
            "type": "object", "additionalProperties": false, "required": ["timing", "seconds", "interactions", "pareto"],
            "properties": {"timing": {"type": "string"}, "seconds": {"type": "string"}, "interactions": {"type": "string"}, "pareto": {"type": "string"}}
          },
          "measures": {"type": "array", "items": {
            "type": "object", "additionalProperties": false, "required": ["key", "label"],
            "properties": {"key": {"$ref": "#/components/schemas/Measure"}, "label": {"type": "string"}}
          }},
          "cost_model": {"$ref": "#/components/schemas/CostModelSection"},
          "pareto": {"$ref": "#/components/schemas/ParetoFronts"},
          "cheapest": {"anyOf": [{"$ref": "#/components/schemas/Cheapest"}, {"type": "null"}], "description": "null without a target."},
          "table1_matches": {"type": "array", "items": {"$ref": "#/components/schemas/Table1Match"}},
          "table1": {"type": "array", "items": {"$ref": "#/components/schemas/Table1Row"}},
          "point_table": {"$ref": "#/components/schemas/PointTable"},
          "figures": {
            "type": "object", "additionalProperties": false, "required": ["fig2", "fig3", "fig4"],
            "properties": {
              "fig2": {"anyOf": [{"$ref": "#/components/schemas/Fig2"}, {"type": "null"}], "description": "null without a done point."},
              "fig3": {
                "type": "object", "additionalProperties": false, "required": ["E_dx", "E_dl"],
                "properties": {"E_dx": {"$ref": "#/components/schemas/OrderSeriesDx"}, "E_dl": {"$ref": "#/components/schemas/OrderSeriesDl"}}
              },
              "fig4": {"$ref": "#/components/schemas/Fig4"}
            }
          }
        }
      },
      "Health": {
        "type": "object", "additionalProperties": false, "required": ["status", "engine_version", "schema_version"],
        "properties": {
          "status": {"const": "ok"},
          "engine_version": {"type": "string"},
          "schema_version": {"type": "integer", "minimum": 1, "description": "The database's schema migration."}
        }
      },
      "OpenApiDocument": {
        "description": "An OpenAPI 3.1 document.",
        "type": "object", "required": ["openapi", "info", "paths"],
        "properties": {"openapi": {"type": "string", "pattern": "^3\\.1\\.[0-9]+$"}, "info": {"type": "object"}, "paths": {"type": "object"}}
      }
    },
    "responses": {
      "BadRequest": {"description": "A query parameter, header or body that cannot be read (unknown or repeated query parameter, bad value, not JSON); `field` names it.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "Unauthorized": {"description": "The server has a token and the request does not carry it.", "headers": {"WWW-Authenticate": {"$ref": "#/components/headers/WWW-Authenticate"}}, "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "NotFound": {"description": "No sweep with this id.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "ContentTooLarge": {"description": "The body is larger than the server takes.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "InvalidSweep": {"description": "A JSON body whose value is not a valid sweep; `field` is the dotted key.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "ServerError": {"description": "500: an internal error (no details); 503: the database is busy, retry after Retry-After seconds; 507: the database is full (its disk or its size limit), nothing of the request was stored, retry once space is freed.", "headers": {"Retry-After": {"$ref": "#/components/headers/Retry-After"}}, "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "Status": {"description": "The sweep's status.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepStatus"}}}}
    }
  },
  "security": [{"bearer": []}],
  "paths": {
    "/healthz": {"get": {"operationId": "healthz", "tags": ["service"], "security": [], "summary": "Liveness; never needs a token.",
      "responses": {
        "200": {"description": "The server is up.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"}}}},
        "400": {"$ref": "#/components/responses/BadRequest"},
        "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/openapi.json": {"get": {"operationId": "openapi", "tags": ["service"], "summary": "This document.",
      "responses": {
        "200": {"description": "The OpenAPI 3.1 document.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/OpenApiDocument"}}}},
        "400": {"$ref": "#/components/responses/BadRequest"},
        "401": {"$ref": "#/components/responses/Unauthorized"}}}},
    "/v1/sweeps": {
      "post": {"operationId": "createSweep", "tags": ["sweeps"], "summary": "Submit a sweep; every point is committed before the 202.",
        "parameters": [{"name": "Idempotency-Key", "in": "header", "schema": {"type": "string", "minLength": 1, "maxLength": 200},
          "description": "1 to 200 printable ASCII characters. Same key and body: the same sweep again; same key, other body: 409."}],
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSpec"}}}},
        "responses": {
          "202": {"description": "Accepted: the sweep and all its points are stored.",
            "headers": {
              "Location": {"description": "The sweep's URL.", "schema": {"type": "string"}},
              "Idempotent-Replayed": {"description": "true when an earlier request with this Idempotency-Key created the sweep.", "schema": {"type": "string", "enum": ["true"]}}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepStatus"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "409": {"description": "The Idempotency-Key was used with another body.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
          "413": {"$ref": "#/components/responses/ContentTooLarge"},
          "422": {"$ref": "#/components/responses/InvalidSweep"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}},
      "get": {"operationId": "listSweeps", "tags": ["sweeps"], "summary": "Sweeps, newest first.",
        "parameters": [{"name": "state", "in": "query", "description": "Only sweeps in this state.", "schema": {"$ref": "#/components/schemas/SweepState"}},
          {"$ref": "#/components/parameters/cursor"}, {"$ref": "#/components/parameters/limit"}],
        "responses": {
          "200": {"description": "A page of sweeps.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepPage"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps:validate": {"post": {"operationId": "validateSweep", "tags": ["sweeps"], "summary": "Dry run: point count and a sample; nothing stored.",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSpec"}}}},
      "responses": {
        "200": {"description": "The spec is valid.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Validation"}}}},
        "400": {"$ref": "#/components/responses/BadRequest"},
        "401": {"$ref": "#/components/responses/Unauthorized"},
        "413": {"$ref": "#/components/responses/ContentTooLarge"},
        "422": {"$ref": "#/components/responses/InvalidSweep"},
        "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getSweep", "tags": ["sweeps"], "summary": "State, counts per state (summing to total), progress, ETA.",
        "responses": {
          "200": {"$ref": "#/components/responses/Status"},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}},
      "delete": {"operationId": "deleteSweep", "tags": ["sweeps"], "summary": "Delete a terminal sweep (its results stay for reuse).",
        "responses": {
          "204": {"description": "Deleted."},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "409": {"description": "The sweep is not terminal: cancel it first.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}/points": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "listPoints", "tags": ["results"], "summary": "Per-point state, attempts and failure reason, in index order.",
        "parameters": [{"name": "state", "in": "query", "description": "Only points in this state.", "schema": {"$ref": "#/components/schemas/PointState"}},
          {"$ref": "#/components/parameters/cursor"}, {"$ref": "#/components/parameters/limit"}],
        "responses": {
          "200": {"description": "A page of points.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/PointsPage"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}/results": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getResults", "tags": ["results"], "summary": "Results of the done points, one row per probe; streamed.",
        "parameters": [{"name": "format", "in": "query", "schema": {"type": "string", "enum": ["json", "csv"]}, "description": "Or Accept: text/csv."},
          {"name": "where", "in": "query", "schema": {"type": "array", "maxItems": 16, "items": {"type": "string"}}, "style": "form", "explode": true,
           "description": "KEY OP VALUE, OP one of = != < <= > >=: KEY an axis key (it selects points, e.g. particles.R_over_dx>=3) or a result column of the sweep (it selects probe rows; VALUE a number, e.g. E_discr<0.001). All must hold."},
          {"$ref": "#/components/parameters/cursor"},
          {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1}, "description": "Points per page; without it every matching point is streamed."}],
        "responses": {
          "200": {"description": "The rows as JSON, or as CSV (the header line is the columns; the next page's cursor is in X-Next-Cursor and Link).",
            "headers": {
              "X-Next-Cursor": {"description": "The cursor of the next page, when there is one.", "schema": {"type": "string"}},
              "Link": {"description": "The next page as rel=\"next\", when there is one.", "schema": {"type": "string"}}},
            "content": {
              "application/json": {"schema": {"$ref": "#/components/schemas/ResultsPage"}},
              "text/csv": {"schema": {"type": "string", "description": "RFC 4180; an empty field is null."}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}/report": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getReport", "tags": ["results"], "summary": "What each discretization of the sweep costs, and the data of the paper's figures, from the done points so far.",
        "parameters": [{"name": "target", "in": "query", "schema": {"type": "number", "exclusiveMinimum": 0}, "description": "Find the cheapest point whose error is at most this."},
          {"name": "fig2_point", "in": "query", "schema": {"type": "integer", "minimum": 0}, "description": "Point index drawn in Fig. 2 (a done point)."}],
        "responses": {
          "200": {"description": "The report.", "headers": {"Cache-Control": {"description": "no-store: a running sweep's report changes.", "schema": {"type": "string"}}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Report"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}/points/{index}/scene.svg": {
      "parameters": [{"$ref": "#/components/parameters/id"},
        {"name": "index", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 0}, "description": "The point's index in its sweep."}],
      "get": {"operationId": "getPointScene", "tags": ["results"], "summary": "The discretized scene of one point about one probe, as the engine generates it (the paper's Fig. 1): wall, faces and their quadrature points, the particles in the support (one realization under disorder), the support circle, the probes. 2D scenes.",
        "parameters": [{"name": "probe", "in": "query", "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "The probe whose support is drawn."},
          {"name": "realization", "in": "query", "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "The realization of the disorder drawn."}],
        "responses": {
          "200": {"description": "A self-contained SVG image.", "content": {"image/svg+xml": {"schema": {"type": "string"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"description": "No such sweep, or no such point in it.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
          "422": {"description": "A scene the picture cannot show (3D, or more than 200000 particles in the support); `field` names the key.", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}:cancel": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "post": {"operationId": "cancelSweep", "tags": ["sweeps"], "summary": "Queued points are cancelled at once; running ones finish.",
        "responses": {
          "200": {"description": "The sweep's status after the cancel.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/CancelledSweep"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}},
    "/v1/sweeps/{id}:retry": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "post": {"operationId": "retrySweep", "tags": ["sweeps"], "summary": "Failed and cancelled points go back to the queue.",
        "responses": {
          "200": {"description": "The sweep's status after the retry.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/RetriedSweep"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "404": {"$ref": "#/components/responses/NotFound"},
          "5XX": {"$ref": "#/components/responses/ServerError"}}}}
  }
})json";

}  // namespace

const std::string& openapi_document() {
  static const std::string document = kOpenApi;
  return document;
}

}  // namespace sphbim::service
