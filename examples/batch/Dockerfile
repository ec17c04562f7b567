# The image examples/batch/turntable-indexed-job.yaml runs: shade and lavapipe (Vulkan on
# the CPU) on Debian 12; on GPU nodes, add the vendor's Vulkan driver instead.
#   docker build -f examples/batch/Dockerfile -t shade:latest .
FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --bin shade

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends mesa-vulkan-drivers && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/target/release/shade /usr/local/bin/shade
COPY assets /opt/shade/assets
RUN mkdir -m 0700 /run/shade
ENV XDG_RUNTIME_DIR=/run/shade
ENTRYPOINT []
