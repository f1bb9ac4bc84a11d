// Argoverse 2 motion-forecasting scenario (scenario_<id>.parquet) -> the
// tab-separated text that io/av2_scenario.cc parses. The Parquet decoding is
// hyparquet's (a maintained pure-JavaScript reader, pinned in
// package-lock.json and installed by scripts/setup with `npm ci`).
//
//   node tools/av2/scenario_rows.mjs scenario_<id>.parquet
//
// stdout, on success (exit 0):
//   AV2SCENARIO <scenario_id> <city> <focal_track_id> <num_timestamps> <start_ns> <end_ns>
//   <track_id> <object_type> <object_category> <timestep> <observed 0|1> <x> <y> <heading> <vx> <vy>
//   ... one line per row, in file order
// Numbers are JavaScript's shortest round-trip decimal forms, so the doubles
// arrive exactly. On failure: one line "ERROR <message>" and exit 1.
import { asyncBufferFromFile, parquetMetadataAsync, parquetReadObjects } from 'hyparquet'

const kColumns = ['track_id', 'object_type', 'object_category', 'timestep', 'observed',
  'position_x', 'position_y', 'heading', 'velocity_x', 'velocity_y', 'scenario_id',
  'start_timestamp', 'end_timestamp', 'num_timestamps', 'focal_track_id', 'city']

function fail(message) {
  process.stdout.write(`ERROR ${String(message).replace(/\s+/g, ' ')}\n`)
  process.exit(1)
}

function text(value, column, row) {
  const s = String(value)
  if (value === null || value === undefined || /[\t\n\r]/.test(s)) {
    fail(`row ${row}: column ${column} is empty or holds a tab or line break`)
  }
  return s
}

async function main() {
  const path = process.argv[2]
  if (!path) fail('usage: scenario_rows.mjs scenario_<id>.parquet')
  let file, metadata
  try {
    file = await asyncBufferFromFile(path)
    metadata = await parquetMetadataAsync(file)
  } catch (e) {
    fail(`not a Parquet file: ${e.message}`)
  }
  const names = new Set(metadata.schema.map(s => s.name))
  const missing = kColumns.filter(c => !names.has(c))
  if (missing.length) fail(`not an Argoverse 2 scenario: missing column(s) ${missing.join(', ')}`)
  let rows
  try {
    rows = await parquetReadObjects({ file, columns: kColumns })
  } catch (e) {
    fail(`cannot decode: ${e.message}`)
  }
  if (rows.length === 0) fail('no rows')
  const first = rows[0]
  const out = [`AV2SCENARIO\t${text(first.scenario_id, 'scenario_id', 0)}\t${text(first.city, 'city', 0)}\t` +
    `${text(first.focal_track_id, 'focal_track_id', 0)}\t${first.num_timestamps}\t` +
    `${first.start_timestamp}\t${first.end_timestamp}`]
  rows.forEach((r, i) => {
    out.push([text(r.track_id, 'track_id', i), text(r.object_type, 'object_type', i),
      r.object_category, r.timestep, r.observed ? 1 : 0, r.position_x, r.position_y, r.heading,
      r.velocity_x, r.velocity_y].join('\t'))
  })
  process.stdout.write(out.join('\n') + '\n')
}

main().catch(e => fail(e.message))
