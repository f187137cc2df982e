#include "service/api.hpp"

namespace sphbim::service {

namespace {

// The OpenAPI 3 document. A test checks that its operations are exactly the routes the
// server registers (Api::routes) and that each one answers on a running server.
constexpr const char* kOpenApi = R"json({
  "openapi": "3.0.3",
  "info": {
    "title": "sphbim sweep service",
    "version": "1",
    "description": "Parameter sweeps of SPH-BIM gradient scenes, computed by worker threads and stored in SQLite. Errors are application/problem+json (RFC 9457) with a `field` naming the offending input. With a token, every request but GET /healthz needs `Authorization: Bearer TOKEN`."
  },
  "components": {
    "securitySchemes": {"bearer": {"type": "http", "scheme": "bearer"}},
    "parameters": {
      "id": {"name": "id", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 1}},
      "cursor": {"name": "cursor", "in": "query", "schema": {"type": "string"}, "description": "Opaque cursor: the next_cursor of the previous page."},
      "limit": {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1}}
    },
    "schemas": {
      "Problem": {"type": "object", "required": ["type", "title", "status", "detail"], "properties": {
        "type": {"type": "string"}, "title": {"type": "string"}, "status": {"type": "integer"},
        "detail": {"type": "string"}, "field": {"type": "string"}}},
      "SweepSpec": {"type": "object", "additionalProperties": false, "properties": {
        "base": {"type": "object", "description": "A scene (see README, Scene keys)."},
        "combine": {"type": "string", "enum": ["product", "zip"]},
        "axes": {"type": "array", "items": {"type": "object", "required": ["key"], "properties": {
          "key": {"type": "string", "example": "particles.R_over_dx"},
          "list": {"type": "array"},
          "linspace": {"type": "object", "properties": {"start": {"type": "number"}, "stop": {"type": "number"}, "count": {"type": "integer"}}},
          "logspace": {"type": "object", "properties": {"start": {"type": "number"}, "stop": {"type": "number"}, "count": {"type": "integer"}}},
          "geometric": {"type": "object", "properties": {"start": {"type": "number"}, "ratio": {"type": "number"}, "count": {"type": "integer"}}}}}},
        "force": {"type": "boolean", "description": "Recompute points that already have a result."}}},
      "Counts": {"type": "object", "properties": {
        "queued": {"type": "integer"}, "running": {"type": "integer"}, "done": {"type": "integer"},
        "failed": {"type": "integer"}, "cancelled": {"type": "integer"}}},
      "SweepStatus": {"type": "object", "properties": {
        "id": {"type": "integer"},
        "state": {"type": "string", "enum": ["pending", "running", "done", "failed", "cancelled"]},
        "created_at": {"type": "string", "format": "date-time"},
        "engine_version": {"type": "string"},
        "axis_keys": {"type": "array", "items": {"type": "string"}},
        "force": {"type": "boolean"}, "cancel_requested": {"type": "boolean"},
        "total": {"type": "integer"},
        "counts": {"$ref": "#/components/schemas/Counts"},
        "reused": {"type": "integer", "description": "Done points whose result came from an earlier computation."},
        "progress": {"type": "number", "minimum": 0, "maximum": 1},
        "points_per_second": {"type": "number", "nullable": true},
        "eta_seconds": {"type": "number", "nullable": true},
        "links": {"type": "object"}}},
      "Point": {"type": "object", "properties": {
        "index": {"type": "integer"}, "hash": {"type": "string"}, "parameters": {"type": "object"},
        "state": {"type": "string", "enum": ["queued", "running", "done", "failed", "cancelled"]},
        "attempts": {"type": "integer"}, "reused": {"type": "boolean"},
        "reason": {"type": "string", "nullable": true}, "worker": {"type": "string", "nullable": true},
        "finished_at": {"type": "string", "format": "date-time", "nullable": true}}}
    },
    "responses": {
      "Problem": {"description": "Error", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
      "Status": {"description": "Sweep status", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepStatus"}}}}
    }
  },
  "security": [{"bearer": []}],
  "paths": {
    "/healthz": {"get": {"operationId": "healthz", "security": [], "summary": "Liveness; never needs a token.",
      "responses": {"200": {"description": "ok"}}}},
    "/v1/openapi.json": {"get": {"operationId": "openapi", "summary": "This document.",
      "responses": {"200": {"description": "OpenAPI 3 document"}}}},
    "/v1/sweeps": {
      "post": {"operationId": "createSweep", "summary": "Submit a sweep; every point is committed before the 202.",
        "parameters": [{"name": "Idempotency-Key", "in": "header", "schema": {"type": "string", "maxLength": 200},
          "description": "Same key and body: the same sweep again; same key, other body: 409."}],
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSpec"}}}},
        "responses": {"202": {"description": "Accepted", "headers": {"Location": {"schema": {"type": "string"}}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepStatus"}}}},
          "400": {"$ref": "#/components/responses/Problem"}, "409": {"$ref": "#/components/responses/Problem"},
          "413": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"}}},
      "get": {"operationId": "listSweeps", "summary": "Sweeps, newest first.",
        "parameters": [{"name": "state", "in": "query", "schema": {"type": "string", "enum": ["pending", "running", "done", "failed", "cancelled"]}},
          {"$ref": "#/components/parameters/cursor"}, {"$ref": "#/components/parameters/limit"}],
        "responses": {"200": {"description": "A page: {items: [SweepStatus], next_cursor}"}, "400": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps:validate": {"post": {"operationId": "validateSweep", "summary": "Dry run: point count and a sample; nothing stored.",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSpec"}}}},
      "responses": {"200": {"description": "{valid, point_count, axis_keys, sample}"},
        "400": {"$ref": "#/components/responses/Problem"}, "422": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getSweep", "summary": "State, counts per state (summing to total), progress, ETA.",
        "responses": {"200": {"$ref": "#/components/responses/Status"}, "404": {"$ref": "#/components/responses/Problem"}}},
      "delete": {"operationId": "deleteSweep", "summary": "Delete a terminal sweep (its results stay for reuse).",
        "responses": {"204": {"description": "Deleted"}, "404": {"$ref": "#/components/responses/Problem"}, "409": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}/points": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "listPoints", "summary": "Per-point state, attempts and failure reason.",
        "parameters": [{"name": "state", "in": "query", "schema": {"type": "string", "enum": ["queued", "running", "done", "failed", "cancelled"]}},
          {"$ref": "#/components/parameters/cursor"}, {"$ref": "#/components/parameters/limit"}],
        "responses": {"200": {"description": "A page: {items: [Point], next_cursor}"}, "404": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}/results": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getResults", "summary": "Results of the done points, one row per probe; streamed.",
        "parameters": [{"name": "format", "in": "query", "schema": {"type": "string", "enum": ["json", "csv"]}, "description": "Or Accept: text/csv."},
          {"name": "where", "in": "query", "schema": {"type": "array", "items": {"type": "string"}}, "style": "form", "explode": true,
           "description": "KEY OP VALUE on an axis key, OP one of = != < <= > >=, e.g. particles.R_over_dx>=3."},
          {"$ref": "#/components/parameters/cursor"},
          {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1}, "description": "Points per page; without it every matching point is streamed."}],
        "responses": {"200": {"description": "JSON {columns, items, next_cursor} or CSV (next page in the X-Next-Cursor and Link headers)",
            "content": {"application/json": {}, "text/csv": {}}},
          "400": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}/report": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "get": {"operationId": "getReport", "summary": "What each discretization of the sweep costs, and the data of the paper's figures, from the done points so far (README, \"The report\").",
        "parameters": [{"name": "target", "in": "query", "schema": {"type": "number", "exclusiveMinimum": 0}, "description": "Find the cheapest point whose error is at most this."},
          {"name": "fig2_point", "in": "query", "schema": {"type": "integer", "minimum": 0}, "description": "Point index drawn in Fig. 2."}],
        "responses": {"200": {"description": "The report JSON", "content": {"application/json": {}}},
          "400": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}/points/{index}/scene.svg": {
      "get": {"operationId": "getPointScene", "summary": "The discretized scene of one point about one probe, as the engine generates it (the paper's Fig. 1): wall, faces and their quadrature points, the particles in the support (one realization under disorder), the support circle, the probes. 2D scenes.",
        "parameters": [{"name": "id", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 1}},
          {"name": "index", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 0}, "description": "The point's index in its sweep."},
          {"name": "probe", "in": "query", "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "The probe whose support is drawn."},
          {"name": "realization", "in": "query", "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "The realization of the disorder drawn."}],
        "responses": {"200": {"description": "A self-contained SVG image", "content": {"image/svg+xml": {}}},
          "400": {"description": "A bad probe, realization or query parameter", "content": {"application/problem+json": {}}},
          "404": {"description": "No such sweep or point", "content": {"application/problem+json": {}}},
          "422": {"description": "A scene the picture cannot show (3D, or more than 200000 particles in the support)", "content": {"application/problem+json": {}}}}}},
    "/v1/sweeps/{id}:cancel": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "post": {"operationId": "cancelSweep", "summary": "Queued points are cancelled at once; running ones finish.",
        "responses": {"200": {"$ref": "#/components/responses/Status"}, "404": {"$ref": "#/components/responses/Problem"}}}},
    "/v1/sweeps/{id}:retry": {
      "parameters": [{"$ref": "#/components/parameters/id"}],
      "post": {"operationId": "retrySweep", "summary": "Failed and cancelled points go back to the queue.",
        "responses": {"200": {"$ref": "#/components/responses/Status"}, "404": {"$ref": "#/components/responses/Problem"}}}}
  }
})json";

}  // namespace

const std::string& openapi_document() {
  static const std::string document = kOpenApi;
  return document;
}

}  // namespace sphbim::service
