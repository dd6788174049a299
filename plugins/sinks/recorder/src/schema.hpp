// The take schema, version kSchemaVersion (docs/recording.md describes every column).
#pragma once

namespace mimic::recorder {

inline constexpr const char* kSchemaSql = R"(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE files (role TEXT NOT NULL, path TEXT NOT NULL, sha256 TEXT NOT NULL,
                    content BLOB NOT NULL);
CREATE TABLE frames (frame INTEGER PRIMARY KEY, t_s REAL NOT NULL, recv_unix_s REAL NOT NULL);
CREATE TABLE blobs (frame INTEGER NOT NULL, camera INTEGER NOT NULL, ok INTEGER NOT NULL,
                    status TEXT NOT NULL, count INTEGER NOT NULL, data BLOB NOT NULL,
                    PRIMARY KEY (frame, camera));
CREATE TABLE images (frame INTEGER NOT NULL, camera INTEGER NOT NULL, ok INTEGER NOT NULL,
                     status TEXT NOT NULL, format TEXT NOT NULL, width INTEGER NOT NULL,
                     height INTEGER NOT NULL, stride_bytes INTEGER NOT NULL, pixels BLOB NOT NULL,
                     PRIMARY KEY (frame, camera));
CREATE TABLE poses (id INTEGER PRIMARY KEY, frame INTEGER NOT NULL, t_s REAL NOT NULL,
                    x_mm REAL, y_mm REAL, z_mm REAL, qw REAL, qx REAL, qy REAL, qz REAL,
                    status TEXT NOT NULL, lost_reason TEXT NOT NULL, leds INTEGER NOT NULL,
                    rms_px REAL, recv_unix_s REAL NOT NULL);
CREATE TABLE io (id INTEGER PRIMARY KEY, t_s REAL NOT NULL, signal TEXT NOT NULL, value REAL,
                 recv_unix_s REAL NOT NULL);
)";

}  // namespace mimic::recorder
