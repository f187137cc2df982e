# @redocly/cli's configuration for the service's OpenAPI document (scripts/check-openapi):
# the recommended rules with every warning an error, so the lint passes only with no error
# and no warning.
extends:
  - recommended-strict
rules:
  # The recommended rules ask the document to name a license (and its URL or SPDX id). The
  # project has chosen none (web/package.json says UNLICENSED: no rights granted), and the
  # document must not claim one; turn these back on when the project picks a license.
  info-license: off
  info-license-strict: off
