#include <sonarslam/core/atomic_file.h>
#include "results/csv_table.h"
#include "results/row_reader.h"
#include <sonarslam/results/slam_csv.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <map>
#include <iomanip>
#include <sstream>

namespace sonarslam::results
{
namespace
{
/// Every row file's numbers: 17 significant digits, enough to read back the same double.
std::ostringstream rowStream()
{
  std::ostringstream out;
  out << std::setprecision(17);
  return out;
}

template <typename Row, typename Format>
void writeRows(const std::string& path, const std::string& header, const std::vector<Row>& rows,
               Format format)
{
  std::string text = header;
  for (const auto& row : rows) text += format(row);
  writeTextFileAtomically(path, text);
}

/// step, time, landmark_id, type: the columns an association and an innovation row begin with.
template <typename Record>
void writeUpdateKey(std::ostream& out, const Record& r)
{
  out << r.step << ',' << r.time << ',' << r.landmarkId << ',' << toString(r.type) << ',';
}

template <typename Record>
void readUpdateKey(const RowReader& row, Record& r)
{
  r.step = static_cast<std::size_t>(row.whole("step", 0));
  r.time = row.number("time");
  r.landmarkId = static_cast<int>(row.whole("landmark_id", -2147483648.0));
  r.type = row.type();
}

bool isSymmetricPositiveDefinite(const Eigen::Matrix2d& matrix)
{
  return matrix.allFinite() && matrix(0, 1) == matrix(1, 0) &&
         Eigen::LLT<Eigen::Matrix2d>(matrix).info() == Eigen::Success;
}

const char* const kAssociationsHeader = "step,time,landmark_id,type,z0,z1,r00,r01,r11,initialised";
}  // namespace

std::string associationsHeader() { return std::string(kAssociationsHeader) + "\n"; }

std::string associationRow(const Association& r)
{
  auto out = rowStream();
  writeUpdateKey(out, r);
  out << r.measurement.x() << ',' << r.measurement.y() << ',' << r.covariance(0, 0) << ','
      << r.covariance(0, 1) << ',' << r.covariance(1, 1) << ',' << (r.initialised ? 1 : 0) << '\n';
  return out.str();
}

Association asWrittenToCsv(const Association& row)
{
  Association read = row;
  read.covariance(1, 0) = row.covariance(0, 1);
  return read;
}

void writeAssociationsCsv(const std::string& path, const std::vector<Association>& rows)
{
  writeRows(path, associationsHeader(), rows, associationRow);
}

std::vector<Association> readAssociationsCsv(const std::string& path)
{
  const CsvTable table = readWithHeader(path, kAssociationsHeader);
  std::vector<Association> rows;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const RowReader row(table, r);
    Association a;
    readUpdateKey(row, a);
    a.measurement = {row.number("z0"), row.number("z1")};
    if (a.type == LandmarkType::Line && a.measurement[0] < 0) row.fail("z0", "a line's rho must be >= 0");
    const double r01 = row.number("r01");
    a.covariance << row.number("r00"), r01, r01, row.number("r11");
    if (!isSymmetricPositiveDefinite(a.covariance))
      row.fail("r00,r01,r11", "covariance is not positive definite");
    const long long initialised = row.whole("initialised", 0);
    if (initialised > 1) row.fail("initialised", "must be 0 or 1");
    a.initialised = initialised == 1;
    rows.push_back(a);
  }
  return rows;
}

std::string innovationsHeader()
{
  return "step,time,landmark_id,type,nu0,nu1,bound0,bound1,components,bound0_alone,bound1_alone\n";
}

std::string innovationRow(const Innovation& r)
{
  auto out = rowStream();
  writeUpdateKey(out, r);
  out << r.innovation.x() << ',' << r.innovation.y() << ',' << r.bound2Sigma.x() << ','
      << r.bound2Sigma.y() << ',' << r.components << ',' << r.bound2SigmaAlone.x() << ','
      << r.bound2SigmaAlone.y() << '\n';
  return out.str();
}

void writeInnovationsCsv(const std::string& path, const std::vector<Innovation>& rows)
{
  writeRows(path, innovationsHeader(), rows, innovationRow);
}

InnovationLog readInnovationsCsv(const std::string& path)
{
  const CsvTable table = CsvTable::read(path);
  InnovationLog log;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const RowReader row(table, r);
    Innovation i;
    readUpdateKey(row, i);
    i.innovation = {row.anyNumber("nu0"), row.anyNumber("nu1")};
    i.bound2Sigma = {row.anyNumber("bound0"), row.anyNumber("bound1")};
    if (i.bound2Sigma[0] < 0) row.fail("bound0", "negative bound");
    if (i.bound2Sigma[1] < 0) row.fail("bound1", "negative bound");
    // Files written before range readings have no components column: two components.
    if (table.column("components"))
    {
      const long long components = row.whole("components", 1);
      if (components > 2) row.fail("components", "must be 1 or 2");
      i.components = int(components);
    }
    // Files written before session 22 have no bounds alone: the bounds themselves.
    i.bound2SigmaAlone = i.bound2Sigma;
    if (table.column("bound0_alone") && table.column("bound1_alone"))
    {
      i.bound2SigmaAlone = {row.anyNumber("bound0_alone"), row.anyNumber("bound1_alone")};
      if (i.bound2SigmaAlone[0] < 0) row.fail("bound0_alone", "negative bound");
      if (i.bound2SigmaAlone[1] < 0) row.fail("bound1_alone", "negative bound");
    }
    if (i.innovation.allFinite() && i.bound2Sigma.allFinite())
      log.rows.push_back(i);
    else
      log.nonFiniteLines.push_back(table.lineOf(r));
  }
  return log;
}

InnovationLog innovationLog(const std::vector<Innovation>& rows)
{
  InnovationLog log;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r].innovation.allFinite() && rows[r].bound2Sigma.allFinite())
      log.rows.push_back(rows[r]);
    else
      log.nonFiniteLines.push_back(r + 2);  // after the header line, counted from 1
  return log;
}

std::string poseCovarianceHeader() { return "step,time,pxx,pxy,pxt,pyy,pyt,ptt\n"; }

std::string poseCovarianceRow(const PoseCovariance& p)
{
  auto out = rowStream();
  const auto& c = p.covariance;
  out << p.step << ',' << p.time << ',' << c(0, 0) << ',' << c(0, 1) << ',' << c(0, 2) << ','
      << c(1, 1) << ',' << c(1, 2) << ',' << c(2, 2) << '\n';
  return out.str();
}

PoseCovariance asWrittenToCsv(const PoseCovariance& row)
{
  PoseCovariance read = row;
  read.covariance.triangularView<Eigen::StrictlyLower>() = row.covariance.transpose();
  return read;
}

void writePoseCovarianceCsv(const std::string& path, const std::vector<PoseCovariance>& rows)
{
  writeRows(path, poseCovarianceHeader(), rows, poseCovarianceRow);
}

std::vector<PoseCovariance> readPoseCovarianceCsv(const std::string& path)
{
  const CsvTable table = CsvTable::read(path);
  std::vector<PoseCovariance> rows;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const RowReader row(table, r);
    PoseCovariance p;
    p.step = static_cast<std::size_t>(row.whole("step", 0));
    p.time = row.number("time");
    const double xx = row.number("pxx"), xy = row.number("pxy"), xt = row.number("pxt"),
                 yy = row.number("pyy"), yt = row.number("pyt"), tt = row.number("ptt");
    if (xx < 0 || yy < 0 || tt < 0)
      throw FormatError(path + ":" + std::to_string(table.lineOf(r)) +
                        ": negative variance on the diagonal");
    p.covariance << xx, xy, xt, xy, yy, yt, xt, yt, tt;
    rows.push_back(p);
  }
  return rows;
}

const char* const kMergesHeader = "step,time,absorbed_id,into_id";

std::string mergesHeader() { return std::string(kMergesHeader) + "\n"; }

std::string mergeRow(const LandmarkMerge& r)
{
  auto out = rowStream();
  out << r.step << ',' << r.time << ',' << r.absorbedId << ',' << r.intoId << '\n';
  return out.str();
}

std::vector<LandmarkMerge> readMergesCsv(const std::string& path)
{
  const CsvTable table = readWithHeader(path, kMergesHeader);
  std::vector<LandmarkMerge> rows;
  for (std::size_t r = 0; r < table.rowCount(); ++r)
  {
    const RowReader row(table, r);
    LandmarkMerge m;
    m.step = static_cast<std::size_t>(row.whole("step", 0));
    m.time = row.number("time");
    m.absorbedId = static_cast<int>(row.whole("absorbed_id", 0));
    m.intoId = static_cast<int>(row.whole("into_id", 0));
    if (m.absorbedId == m.intoId) row.fail("into_id", "a landmark cannot be merged into itself");
    if (!rows.empty() && m.step < rows.back().step) row.fail("step", "merges must be in step order");
    rows.push_back(m);
  }
  return rows;
}

int mergeSurvivor(int id, const std::vector<LandmarkMerge>& merges)
{
  // Later merges come later in the list; a chain is at most as long as the list (a cycle
  // would be a corrupt file).
  for (std::size_t hops = 0; hops <= merges.size(); ++hops)
  {
    const auto found = std::find_if(merges.rbegin(), merges.rend(),
                                    [&](const LandmarkMerge& m) { return m.absorbedId == id; });
    if (found == merges.rend()) return id;
    id = found->intoId;
  }
  throw FormatError("merges: the merges form a cycle through landmark " + std::to_string(id));
}

void applyMerges(std::vector<Association>& associations, const std::vector<LandmarkMerge>& merges)
{
  relabelMerged(associations, merges);
}

}  // namespace sonarslam::results
