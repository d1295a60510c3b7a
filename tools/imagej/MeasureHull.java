// feedcov: ImageJ's Analyze Particles with a convex-hull perimeter per particle, for
// side-by-side comparison with feedcov measure. GPL-3.0-or-later.
// Build and run: see tools/imagej_compare.sh.
// Usage: MeasureHull IMAGE METHOD OUT.csv [minSize]
// Converts to 8-bit grey, sets ImageJ's auto threshold METHOD (e.g. "Default"), analyses
// particles with edge exclusion (8-connected, holes included), and writes per particle
// X,Y (centroid, pixels), Area (pixel count), Perim. (ImageJ's traced perimeter) and
// HullPerim (perimeter of the ROI's convex hull, ImageJ's polygon through pixel corners).
// The times printed: reading the file (IJ.openImage), then thresholding, Analyze Particles
// and the hulls; not the JVM's start-up.
import ij.*;
import ij.gui.*;
import ij.measure.*;
import ij.plugin.filter.ParticleAnalyzer;
import ij.plugin.frame.RoiManager;
import ij.process.*;
import java.awt.Polygon;
import java.io.*;

public class MeasureHull {
  /** The perimeter of each ROI's convex hull (ImageJ's, through the pixel corners). */
  static double[] hullPerimeters(Roi[] rois) {
    double[] hull = new double[rois.length];
    for (int i = 0; i < rois.length; i++) {
      Polygon p = rois[i].getConvexHull();
      double s = 0;
      for (int k = 0; k < p.npoints; k++) {
        int j = (k + 1) % p.npoints;
        s += Math.hypot(p.xpoints[j] - p.xpoints[k], p.ypoints[j] - p.ypoints[k]);
      }
      hull[i] = s;
    }
    return hull;
  }

  public static void main(String[] a) throws Exception {
    long tOpen = System.nanoTime();
    ImagePlus imp = IJ.openImage(a[0]);
    if (imp == null) { System.err.println("cannot open " + a[0]); System.exit(1); }
    long t0 = System.nanoTime();
    if (imp.getType() != ImagePlus.GRAY8) new ImageConverter(imp).convertToGray8();
    ImageProcessor ip = imp.getProcessor();
    ip.setAutoThreshold(a[1]);
    double minSize = a.length > 3 ? Double.parseDouble(a[3]) : 0;
    int meas = Measurements.AREA | Measurements.CENTROID | Measurements.PERIMETER;
    int opts = ParticleAnalyzer.EXCLUDE_EDGE_PARTICLES | ParticleAnalyzer.INCLUDE_HOLES
        | ParticleAnalyzer.ADD_TO_MANAGER;
    ResultsTable rt = new ResultsTable();
    RoiManager rm = new RoiManager(true);
    ParticleAnalyzer.setRoiManager(rm);
    ParticleAnalyzer pa = new ParticleAnalyzer(opts, meas, rt, minSize, Double.POSITIVE_INFINITY);
    pa.setHideOutputImage(true);
    pa.analyze(imp, ip);
    Roi[] rois = rm.getRoisAsArray();
    double[] hull = hullPerimeters(rois);
    long t1 = System.nanoTime();
    try (PrintWriter w = new PrintWriter(new FileWriter(a[2]))) {
      w.println("X,Y,Area,Perim.,HullPerim");
      for (int i = 0; i < rt.size(); i++)
        w.printf(java.util.Locale.ROOT, "%.4f,%.4f,%.1f,%.4f,%.4f%n", rt.getValue("X", i),
            rt.getValue("Y", i), rt.getValue("Area", i), rt.getValue("Perim.", i),
            i < hull.length ? hull[i] : Double.NaN);
    }
    System.out.printf(java.util.Locale.ROOT,
        "imagej %s particles %d open %.3f s analyze %.3f s%n", a[0], rt.size(),
        (t0 - tOpen) / 1e9, (t1 - t0) / 1e9);
    System.exit(0);
  }
}
