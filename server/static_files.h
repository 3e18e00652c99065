/*
 * static_files.h -- the web viewer's files (GET / and GET /static/...),
 * embedded in the daemon at build time, so that the binary serves them
 * with nothing installed beside it and no network.
 *
 * SRV_STATIC_ASSETS is the one table: symbol, URL path, source file (read
 * by the assembler's .incbin, relative to the repository root where make
 * runs), media type and cache policy. three.js is Debian's libjs-three
 * (r111): its ES module build and OrbitControls, kept at the same relative
 * places as in /usr/share/javascript/three, because OrbitControls imports
 * "../../../build/three.module.js". SRV_THREE_DIR is set by the Makefile
 * (THREE_DIR).
 */
#ifndef SRV_STATIC_FILES_H
#define SRV_STATIC_FILES_H

#include <microhttpd.h>
#include <stddef.h>

#ifndef SRV_THREE_DIR
#define SRV_THREE_DIR "/usr/share/javascript/three"
#endif

#define SRV_VIEWER_DIR "server/viewer/"
#define SRV_JS         "text/javascript; charset=utf-8"

/* The viewer's own files change with the daemon: always revalidated (the
 * ETag makes that a 304). three.js changes only with the package. */
#define SRV_CACHE_REVALIDATE "no-cache"
#define SRV_CACHE_DAY        "public, max-age=86400"

#define SRV_STATIC_ASSETS(X)                                                                       \
    X(index_html, "/", SRV_VIEWER_DIR "index.html", "text/html; charset=utf-8",                    \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(viewer_css, "/static/viewer.css", SRV_VIEWER_DIR "viewer.css", "text/css; charset=utf-8",    \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(icon_svg, "/static/icon.svg", SRV_VIEWER_DIR "icon.svg", "image/svg+xml",                    \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(main_js, "/static/main.js", SRV_VIEWER_DIR "main.js", SRV_JS, SRV_CACHE_REVALIDATE)          \
    X(api_client_js, "/static/api_client.js", SRV_VIEWER_DIR "api_client.js", SRV_JS,              \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(params_form_js, "/static/params_form.js", SRV_VIEWER_DIR "params_form.js", SRV_JS,           \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(beta_slider_js, "/static/beta_slider.js", SRV_VIEWER_DIR "beta_slider.js", SRV_JS,           \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(mesh_parse_js, "/static/mesh_parse.js", SRV_VIEWER_DIR "mesh_parse.js", SRV_JS,              \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(surface_view_js, "/static/surface_view.js", SRV_VIEWER_DIR "surface_view.js", SRV_JS,        \
      SRV_CACHE_REVALIDATE)                                                                        \
    X(uv_view_js, "/static/uv_view.js", SRV_VIEWER_DIR "uv_view.js", SRV_JS, SRV_CACHE_REVALIDATE) \
    X(figures_js, "/static/figures.js", SRV_VIEWER_DIR "figures.js", SRV_JS, SRV_CACHE_REVALIDATE) \
    X(three_js, "/static/three/build/three.module.js", SRV_THREE_DIR "/build/three.module.js",     \
      SRV_JS, SRV_CACHE_DAY)                                                                       \
    X(orbit_js, "/static/three/examples/jsm/controls/OrbitControls.js",                            \
      SRV_THREE_DIR "/examples/jsm/controls/OrbitControls.js", SRV_JS, SRV_CACHE_DAY)

struct srv_asset {
    const char *path; /* the URL path */
    const char *data;
    size_t len;
    const char *ctype, *cache_control;
    const char *etag; /* a strong validator of the bytes, quotes included */
};

/* The embedded file at this URL path, or NULL. */
const struct srv_asset *srv_static_find(const char *path);

struct request;
/* Answers rq (GET or HEAD of / or /static/...): the file with its media
 * type, Cache-Control and ETag; 304 when If-None-Match names the ETag;
 * a not_found problem for a path the table lacks. */
enum MHD_Result srv_static_answer(struct request *rq, struct MHD_Connection *conn);

#endif
