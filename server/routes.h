/*
 * routes.h -- the one table of the daemon's routes. http.c dispatches on it,
 * metrics.c labels by it, and tests/http/test_routes.c checks that
 * server/openapi.json describes exactly these (method, path) pairs.
 * GET routes also answer HEAD. A SRV_EXACT row matches its path alone; a
 * SRV_PREFIX row (a path ending in '/') every path below it: a tree of
 * files, documented as "<path>{asset}".
 */
#ifndef SRV_ROUTES_H
#define SRV_ROUTES_H

#define SRV_ROUTES(X)                                                                              \
    X(SRV_ROUTE_PARAMETERIZE, "POST", "/v1/parameterize", SRV_EXACT)                               \
    X(SRV_ROUTE_LIVEZ, "GET", "/livez", SRV_EXACT)                                                 \
    X(SRV_ROUTE_READYZ, "GET", "/readyz", SRV_EXACT)                                               \
    X(SRV_ROUTE_METRICS, "GET", "/metrics", SRV_EXACT)                                             \
    X(SRV_ROUTE_VERSION, "GET", "/v1/version", SRV_EXACT)                                          \
    X(SRV_ROUTE_OPENAPI, "GET", "/v1/openapi.json", SRV_EXACT)                                     \
    X(SRV_ROUTE_VIEWER, "GET", "/", SRV_EXACT)                                                     \
    X(SRV_ROUTE_STATIC, "GET", "/static/", SRV_PREFIX)

enum srv_route_match { SRV_EXACT, SRV_PREFIX };

enum srv_route_id {
#define SRV_ROUTE_ENUM_(id, method, path, match) id,
    SRV_ROUTES(SRV_ROUTE_ENUM_)
#undef SRV_ROUTE_ENUM_
        SRV_ROUTE_COUNT,
    SRV_ROUTE_OTHER = SRV_ROUTE_COUNT /* metrics label for unknown paths */
};

#endif
