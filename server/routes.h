/*
 * routes.h -- the one table of the daemon's routes. http.c dispatches on it,
 * metrics.c labels by it, and tests/http/test_routes.c checks that
 * server/openapi.json describes exactly these (method, path) pairs.
 * GET routes also answer HEAD.
 */
#ifndef SRV_ROUTES_H
#define SRV_ROUTES_H

#define SRV_ROUTES(X)                                                                              \
    X(SRV_ROUTE_PARAMETERIZE, "POST", "/v1/parameterize")                                          \
    X(SRV_ROUTE_LIVEZ, "GET", "/livez")                                                            \
    X(SRV_ROUTE_READYZ, "GET", "/readyz")                                                          \
    X(SRV_ROUTE_METRICS, "GET", "/metrics")                                                        \
    X(SRV_ROUTE_VERSION, "GET", "/v1/version")                                                     \
    X(SRV_ROUTE_OPENAPI, "GET", "/v1/openapi.json")

enum srv_route_id {
#define SRV_ROUTE_ENUM_(id, method, path) id,
    SRV_ROUTES(SRV_ROUTE_ENUM_)
#undef SRV_ROUTE_ENUM_
        SRV_ROUTE_COUNT,
    SRV_ROUTE_OTHER = SRV_ROUTE_COUNT /* metrics label for unknown paths */
};

#endif
