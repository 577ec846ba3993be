"""JSON Schemas (draft 7) of the documents of OGC API - Processes - Part 1: Core 1.0 (OGC 18-062r2),
written here from the standard's requirements, so that the server's answers are checked against
the standard and not against the server's own /api document:

- landingPage (7.2): links, with service-desc, conformance and processes among them;
- confClasses (7.4): conformsTo, a list of URIs;
- exception (7.x, RFC 7807): type required; title, status, detail, instance;
- processSummary / processList (7.9): id and version required; jobControlOptions among
  sync-execute, async-execute, dismiss; outputTransmission among value, reference; links;
- process (7.10, ogc-process-description): a summary with inputs and outputs, each a description
  with a schema; an input's minOccurs and maxOccurs (an integer or "unbounded");
- statusInfo (7.12): jobID, status and type ("process") required; status among accepted, running,
  successful, failed, dismissed; progress 0-100; the times as RFC 3339 date-times;
- jobList (job-list class, 11): jobs (statusInfo) and links;
- results (7.13): each output by value (a plain value that is not an object, or a qualified value
  {"value", "mediaType", "encoding", "schema"}) or by reference (a link).
"""

import re


def obj(required, properties):
    """An object schema: these keys required, these properties' schemas."""
    return {"type": "object", "required": required, "properties": properties}


LINK = obj(["href"], {
    "href": {"type": "string", "minLength": 1},
    "rel": {"type": "string"},
    "type": {"type": "string"},
    "hreflang": {"type": "string"},
    "title": {"type": "string"},
})
LINKS = {"type": "array", "items": LINK}

# RFC 3339 date-time (section 5.6), as statusInfo's times are.
DATE_TIME = {"type": "string",
             "pattern": r"^\d{4}-\d{2}-\d{2}[Tt]\d{2}:\d{2}:\d{2}(\.\d+)?([Zz]|[+-]\d{2}:\d{2})$"}

LANDING_PAGE = obj(["links"], {"title": {"type": "string"}, "description": {"type": "string"}, "links": LINKS})

CONF_CLASSES = obj(["conformsTo"], {"conformsTo": {"type": "array", "minItems": 1,
                                                   "items": {"type": "string", "pattern": "^https?://"}}})

EXCEPTION = obj(["type"], {
    "type": {"type": "string", "minLength": 1},
    "title": {"type": "string"},
    "status": {"type": "integer", "minimum": 100, "maximum": 599},
    "detail": {"type": "string"},
    "instance": {"type": "string"},
})

DESCRIPTION = {"title": {"type": "string"}, "description": {"type": "string"},
               "keywords": {"type": "array", "items": {"type": "string"}}}

PROCESS_SUMMARY = obj(["id", "version"], dict(DESCRIPTION, **{
    "id": {"type": "string", "minLength": 1},
    "version": {"type": "string", "minLength": 1},
    "jobControlOptions": {"type": "array", "items": {"enum": ["sync-execute", "async-execute", "dismiss"]}},
    "outputTransmission": {"type": "array", "items": {"enum": ["value", "reference"]}},
    "links": LINKS,
}))

PROCESS_LIST = obj(["processes", "links"], {"processes": {"type": "array", "items": PROCESS_SUMMARY}, "links": LINKS})

INPUT_DESCRIPTION = obj(["schema"], dict(DESCRIPTION, **{
    "minOccurs": {"type": "integer", "minimum": 0},
    "maxOccurs": {"anyOf": [{"type": "integer", "minimum": 0}, {"const": "unbounded"}]},
    "schema": {"type": "object"},
}))

OUTPUT_DESCRIPTION = obj(["schema"], dict(DESCRIPTION, schema={"type": "object"}))

PROCESS = {
    "allOf": [PROCESS_SUMMARY, {
    "type": "object",
    "required": ["inputs", "outputs"],
    "properties": {
            "inputs": {"type": "object", "additionalProperties": INPUT_DESCRIPTION},
            "outputs": {"type": "object", "minProperties": 1, "additionalProperties": OUTPUT_DESCRIPTION},
        },
    }],
}

STATUS_INFO = obj(["jobID", "status", "type"], {
    "processID": {"type": "string"},
    "type": {"const": "process"},
    "jobID": {"type": "string", "minLength": 1},
    "status": {"enum": ["accepted", "running", "successful", "failed", "dismissed"]},
    "message": {"type": "string"},
    "created": DATE_TIME,
    "started": DATE_TIME,
    "finished": DATE_TIME,
    "updated": DATE_TIME,
    "progress": {"type": "integer", "minimum": 0, "maximum": 100},
    "links": LINKS,
})

JOB_LIST = obj(["jobs", "links"], {"jobs": {"type": "array", "items": STATUS_INFO}, "links": LINKS})

QUALIFIED_VALUE = obj(["value"], {"value": {}, "mediaType": {"type": "string"}, "encoding": {"type": "string"},
                                   "schema": {"type": "object"}})
# By value: anything but an object (which would be ambiguous), a qualified value, or a link.
INLINE_OR_REF = {"anyOf": [{"not": {"type": "object"}}, QUALIFIED_VALUE, LINK]}
RESULTS = {"type": "object", "additionalProperties": INLINE_OR_REF}

SCHEMAS = {
    "landingPage": LANDING_PAGE, "confClasses": CONF_CLASSES, "exception": EXCEPTION,
    "processList": PROCESS_LIST, "process": PROCESS, "statusInfo": STATUS_INFO, "jobList": JOB_LIST,
    "results": RESULTS,
}

# The conformance classes of Part 1 (18-062r2, annex A).
CONFORMANCE_CLASSES = {
    "http://www.opengis.net/spec/ogcapi-processes-1/1.0/conf/" + c
    for c in ("core", "ogc-process-description", "json", "html", "oas30", "job-list", "callback", "dismiss")
}


def is_rfc3339(text):
    return re.match(DATE_TIME["pattern"], text) is not None
