# The parts of .ci/run, one a job (its header says what each checks). Each job
# runs on Debian 12, as the README's newcomer has it: root, apt, and the
# operating system's python3.
name: CI

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  lint:
    name: Lint and format; the lock, CITATION.cff and this file checked
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 20
    steps:
      # a stock Debian 12 machine has these; the container image does not
      - name: Install git and python3
        run: apt-get update -qq && apt-get install -y -qq git python3 ca-certificates
      - uses: actions/checkout@v4
      - name: .ci/run lint
        run: bash .ci/run lint

  tests:
    name: Tests (the README's test command)
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 60
    steps:
      # a stock Debian 12 machine has these; the container image does not
      - name: Install git and python3
        run: apt-get update -qq && apt-get install -y -qq git python3 ca-certificates
      - uses: actions/checkout@v4
      - name: .ci/run tests
        run: bash .ci/run tests

  rebuild:
    name: Clean-clone rebuild of the paper against the baselines
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 30
    steps:
      # a stock Debian 12 machine has these; the container image does not
      - name: Install git and python3
        run: apt-get update -qq && apt-get install -y -qq git python3 ca-certificates
      - uses: actions/checkout@v4
      - name: .ci/run rebuild
        run: bash .ci/run rebuild

  report:
    name: The HTML report in headless Chromium
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 30
    steps:
      # a stock Debian 12 machine has these; the container image does not
      - name: Install git and python3
        run: apt-get update -qq && apt-get install -y -qq git python3 ca-certificates
      - uses: actions/checkout@v4
      - name: .ci/run report
        run: bash .ci/run report

  slurm:
    name: Slurm sweep on a single-node cluster
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 30
    steps:
      # a stock Debian 12 machine has these; the container image does not
      - name: Install git and python3
        run: apt-get update -qq && apt-get install -y -qq git python3 ca-certificates
      - uses: actions/checkout@v4
      - name: .ci/run slurm
        run: bash .ci/run slurm
