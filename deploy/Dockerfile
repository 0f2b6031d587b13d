# CoMuRoS image: Debian 12, packages through deploy/setup.sh (the same lists
# as a developer machine and CI), a release build, every executable on PATH.
# Built by `docker-compose -f deploy/compose.yaml build` (context: the repository root).
FROM debian:12

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/comuros

# Packages first, from the package lists only, so editing the source does not
# invalidate this (large) layer.
COPY deploy/setup.sh deploy/setup.sh
COPY deploy/packages/ deploy/packages/
RUN bash deploy/setup.sh && rm -rf /var/lib/apt/lists/*

COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMUROS_BUILD_TESTS=OFF \
 && cmake --build build -j"$(nproc)" \
 && rm -rf build/CMakeFiles build/*/CMakeFiles

# COMUROS_HOME: where scenarios/, robots/types/ and deploy/ are (compose mounts
# the repository's copies over them, read-only).
ENV PATH=/opt/comuros/build/bin:${PATH} \
    COMUROS_HOME=/opt/comuros

# Services run unprivileged; the task manager's journal lives in the state volume.
RUN useradd --system --home-dir /var/lib/comuros --create-home comuros \
 && mkdir -p /tmp/comuros-state && chown comuros:comuros /tmp/comuros-state
USER comuros

CMD ["comuros", "--help"]
