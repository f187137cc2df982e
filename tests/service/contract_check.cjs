// The contract check: every recorded exchange with the real server is held to the schema the
// server's own OpenAPI document gives for its operation, status and content type, by a real
// JSON-schema validator (Ajv, JSON Schema 2020-12, which OpenAPI 3.1 schemas are). Also checks
// that every operation of the document was exercised with a success and an error answer.
//
//   node contract_check.cjs NODE_MODULES EXCHANGES.json
//
// EXCHANGES.json: {"openapi": "<the document's text as served>", "exchanges": [{"method":
// "GET", "path": "/v1/sweeps/{id}" (the document's path), "url": "...", "status": 200,
// "content_type": "...", "body": "<text>", "request_body": "<text>" (optional; given when the
// request is meant to be valid, and then checked against the requestBody schema)}]}.
// Prints one line per exchange; exit status 1 if any check fails, 2 on bad usage.
"use strict";

const fs = require("fs");
const path = require("path");

function usage(message) {
  console.error(`contract_check: ${message}`);
  console.error("usage: node contract_check.cjs NODE_MODULES EXCHANGES.json");
  process.exit(2);
}

if (process.argv.length !== 4) usage("expected two arguments");
const [nodeModules, exchangesFile] = process.argv.slice(2);
function load(name) {
  try {
    return require(path.resolve(nodeModules, name));
  } catch (e) {
    usage(`cannot load ${name} from ${nodeModules} (run npm ci in web/, or build the ` +
          `sphbim_web target, which does): ${e.message}`);
  }
}
const Ajv2020 = load("ajv/dist/2020").default;
const addFormats = load("ajv-formats").default;

const recorded = JSON.parse(fs.readFileSync(exchangesFile, "utf8"));
const doc = JSON.parse(recorded.openapi);
if (!/^3\.1\./.test(doc.openapi)) usage(`expected an OpenAPI 3.1 document, got ${doc.openapi}`);

// The document's schemas as one JSON Schema resource, their "#/components/schemas/X"
// references rewritten into it. Strict mode: a keyword Ajv does not know is an error, and so
// is a keyword without the type it applies to. Relaxed: strictRequired, since a schema that
// extends another by allOf requires members the other one defines; strictTuples, since the
// results' columns are an open tuple (index, hash, then any number of names).
const base = "https://sphbim.invalid/schemas";
const schemaRef = "#/components/schemas/";
function rebase(node) {
  if (Array.isArray(node)) return node.map(rebase);
  if (node === null || typeof node !== "object") return node;
  const out = {};
  for (const [key, value] of Object.entries(node)) {
    if (key === "$ref" && typeof value === "string") {
      if (!value.startsWith(schemaRef)) usage(`a schema refers outside the schemas: ${value}`);
      out[key] = `${base}#/$defs/${value.slice(schemaRef.length)}`;
    } else {
      out[key] = rebase(value);
    }
  }
  return out;
}
const ajv = new Ajv2020({
  strict: true,
  strictRequired: false,
  strictTuples: false,
  allowUnionTypes: true,
  allErrors: true,
});
addFormats(ajv);
ajv.addSchema({$id: base, $defs: rebase(doc.components.schemas)});
const validators = new Map();
/// Ajv's validator of an operation's schema; a schema Ajv refuses (strict mode) is a failure.
function validatorFor(schema) {
  const key = JSON.stringify(schema);
  if (!validators.has(key)) {
    try {
      validators.set(key, ajv.compile(rebase(schema)));
    } catch (e) {
      const refused = () => false;
      refused.errors = [{instancePath: "", message: `the schema does not compile: ${e.message}`}];
      validators.set(key, refused);
    }
  }
  return validators.get(key);
}

function resolve(node) {
  while (node && node.$ref) {
    const parts = node.$ref.replace(/^#\//, "").split("/");
    node = parts.reduce((n, p) => n[p.replace(/~1/g, "/").replace(/~0/g, "~")], doc);
  }
  return node;
}

function mediaType(contentType) {
  return (contentType || "").split(";")[0].trim().toLowerCase();
}

function isJson(media) {
  return media === "application/json" || media.endsWith("+json");
}

const failures = [];
const covered = new Map();  // "METHOD path" -> {success, error}
function check(x) {
  const name = `${x.method} ${x.url} -> ${x.status} ${mediaType(x.content_type) || "(no body)"}`;
  const problems = [];
  const item = doc.paths[x.path];
  const operation = item && item[x.method.toLowerCase()];
  if (!operation) return [name, [`the document has no operation ${x.method} ${x.path}`]];
  const op = `${x.method} ${x.path}`;
  const seen = covered.get(op) || {success: false, error: false};
  if (x.status >= 200 && x.status < 300) seen.success = true;
  if (x.status >= 400 && x.status < 500) seen.error = true;
  covered.set(op, seen);
  // The request, when it is meant to be valid.
  if (x.request_body !== undefined) {
    const body = resolve(operation.requestBody);
    const media = body && body.content && body.content["application/json"];
    if (!media) {
      problems.push("a request body was sent but the operation documents none");
    } else {
      const validate = validatorFor(media.schema);
      if (!validate(JSON.parse(x.request_body))) {
        problems.push(`request body: ${ajv.errorsText(validate.errors)}`);
      }
    }
  }
  // The response: the documented status (exact, then 4XX / 5XX, then default).
  const responses = operation.responses;
  const documented = responses[String(x.status)] || responses[`${String(x.status)[0]}XX`] ||
                     responses.default;
  if (!documented) return [name, problems.concat(`status ${x.status} is not documented`)];
  const response = resolve(documented);
  const media = mediaType(x.content_type);
  if (!response.content) {
    if (x.body.length > 0) problems.push("a body where the document gives none");
    return [name, problems];
  }
  const entry = response.content[media];
  if (!entry) {
    return [name, problems.concat(`content type "${media}" is not documented (documented: ` +
                                  `${Object.keys(response.content).join(", ")})`)];
  }
  if (!entry.schema) return [name, problems.concat("the document gives no schema")];
  let value = x.body;
  if (isJson(media)) {
    try {
      value = JSON.parse(x.body);
    } catch (e) {
      return [name, problems.concat(`the body is not JSON: ${e.message}`)];
    }
  }
  const validate = validatorFor(entry.schema);
  if (!validate(value)) problems.push(ajv.errorsText(validate.errors, {separator: "\n    "}));
  return [name, problems];
}

for (const x of recorded.exchanges) {
  const [name, problems] = check(x);
  if (problems.length === 0) {
    console.log(`ok    ${name}`);
  } else {
    console.log(`FAIL  ${name}\n    ${problems.join("\n    ")}`);
    failures.push(name);
  }
}
for (const [p, item] of Object.entries(doc.paths)) {
  for (const method of Object.keys(item)) {
    if (method === "parameters") continue;
    const op = `${method.toUpperCase()} ${p}`;
    const seen = covered.get(op) || {};
    if (!seen.success || !seen.error) {
      console.log(`FAIL  ${op}: not exercised with ${seen.success ? "" : "a 2xx "}` +
                  `${!seen.success && !seen.error ? "and " : ""}${seen.error ? "" : "a 4xx "}answer`);
      failures.push(op);
    }
  }
}
console.log(`${recorded.exchanges.length} exchanges, ${failures.length} failures`);
process.exit(failures.length === 0 ? 0 : 1);
