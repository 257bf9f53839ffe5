# Screener on Debian 12 (bookworm): the same packages scripts/build installs.
# Build from the repository root: docker build -f docker/Dockerfile -t screener .
FROM debian:bookworm

RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      cmake ninja-build g++ pkg-config git ca-certificates \
      libboost-dev libboost-system-dev libssl-dev \
      nlohmann-json3-dev libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev \
      libsqlite3-dev sqlite3 \
      libtorch-dev libopenblas0-pthread \
      liblinear-dev libfasttext-dev \
      libgtest-dev libgmock-dev libbenchmark-dev python3 python3-jsonschema python3-yaml openssl \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/screener
COPY . .
RUN scripts/build

# The main job: generates the default cohort on first start (into /data).
ENV SCREENER_DATA=/data
VOLUME /data
CMD ["scripts/serve"]
