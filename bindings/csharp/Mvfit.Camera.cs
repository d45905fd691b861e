// Mvfit.Camera.cs - cameras and rigs (mvfit/camera.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class RigHandle : MvfitHandle
    {
        public RigHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_rig_free(handle); return true; }
    }

    public enum DistortionModel : int { None = 0, OpenCv = 1, Fisheye = 2 }

    public enum CalibFormat : int { Auto = 0, Toml = 1, Yaml = 2, Qualisys = 3, Json = 4 }

    public enum UndistortOutput : int { Normalized = 0, Pixels = 1 }

    /// <summary>C struct mvfit_camera_desc (280 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeCameraDesc
    {
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 64)] public byte[] name;
        public int width;
        public int height;
        public double fx, fy, cx, cy, skew;
        public int distortion_model;
        public int reserved_;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 8)] public double[] distortion;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 9)] public double[] rotation;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public double[] translation;
    }

    /// <summary>C struct mvfit_rig_load_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeRigLoadOptions
    {
        public uint version;
        public int format;
        public double units_to_metres;
    }

    /// <summary>One camera. Extrinsics world to camera: x_cam = R x_world + t
    /// (metres, OpenCV axes). Rotation is row-major 3x3.</summary>
    public sealed class Camera
    {
        public string Name = "";
        public int Width, Height;
        public double Fx, Fy, Cx, Cy, Skew;
        public DistortionModel DistortionModel = DistortionModel.None;
        public double[] Distortion = new double[8];
        public double[] Rotation = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
        public double[] Translation = new double[3];

        /// <summary>A pinhole camera at centre looking at target; up is the world's
        /// up direction (the image's y axis points the other way, as in OpenCV).</summary>
        public static Camera LookAt(string name, double[] centre, double[] target, double[] up,
                                    double focalPx, int width, int height)
        {
            double[] z = Unit(Sub(target, centre));
            double[] x = Unit(Cross(z, up));
            double[] y = Cross(z, x);
            var c = new Camera { Name = name, Width = width, Height = height, Fx = focalPx, Fy = focalPx,
                                 Cx = width / 2.0, Cy = height / 2.0 };
            c.Rotation = new[] { x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2] };
            for (int r = 0; r < 3; r++)
                c.Translation[r] = -(c.Rotation[3 * r] * centre[0] + c.Rotation[3 * r + 1] * centre[1] +
                                     c.Rotation[3 * r + 2] * centre[2]);
            return c;
        }

        static double[] Sub(double[] a, double[] b) { return new[] { a[0] - b[0], a[1] - b[1], a[2] - b[2] }; }
        static double[] Cross(double[] a, double[] b)
        {
            return new[] { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
        }
        static double[] Unit(double[] a)
        {
            double n = Math.Sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            return new[] { a[0] / n, a[1] / n, a[2] / n };
        }

        internal NativeCameraDesc ToNative()
        {
            var d = new NativeCameraDesc();
            Native.Check(Native.mvfit_camera_desc_init(ref d));
            byte[] n = System.Text.Encoding.UTF8.GetBytes(Name ?? "");
            if (n.Length >= 64 || Array.IndexOf(n, (byte)0) >= 0)
                throw new MvfitException(ErrorCode.InvalidArgument, "camera name '" + Name + "' must be under 64 bytes without NUL");
            d.name = new byte[64];
            Array.Copy(n, d.name, n.Length);
            d.width = Width; d.height = Height;
            d.fx = Fx; d.fy = Fy; d.cx = Cx; d.cy = Cy; d.skew = Skew;
            d.distortion_model = (int)DistortionModel;
            d.distortion = Fixed(Distortion, 8, "Distortion");
            d.rotation = Fixed(Rotation, 9, "Rotation");
            d.translation = Fixed(Translation, 3, "Translation");
            return d;
        }

        static double[] Fixed(double[] a, int n, string what)
        {
            if (a == null || a.Length != n) throw new ArgumentException(what + " must hold " + n + " values");
            return (double[])a.Clone();
        }

        internal static Camera FromNative(NativeCameraDesc d)
        {
            int len = Array.IndexOf(d.name, (byte)0);
            if (len < 0) len = d.name.Length;
            return new Camera
            {
                Name = System.Text.Encoding.UTF8.GetString(d.name, 0, len),
                Width = d.width, Height = d.height,
                Fx = d.fx, Fy = d.fy, Cx = d.cx, Cy = d.cy, Skew = d.skew,
                DistortionModel = (DistortionModel)d.distortion_model,
                Distortion = d.distortion, Rotation = d.rotation, Translation = d.translation,
            };
        }
    }

    /// <summary>An immutable, ordered set of named cameras; shareable across threads.</summary>
    public sealed class Rig : IDisposable
    {
        internal readonly RigHandle Handle;

        Rig(RigHandle h) { Handle = h; }

        public void Dispose() { Handle.Dispose(); }

        public static Rig FromCameras(Camera[] cameras)
        {
            var d = new NativeCameraDesc[cameras.Length];
            for (int i = 0; i < d.Length; i++) d[i] = cameras[i].ToNative();
            RigHandle h;
            Native.Check(Native.mvfit_rig_new(out h, d, new UIntPtr((uint)d.Length)));
            return new Rig(h);
        }

        static NativeRigLoadOptions Options(CalibFormat format, double unitsToMetres)
        {
            var o = new NativeRigLoadOptions();
            Native.Check(Native.mvfit_rig_load_options_init(ref o, 1));
            o.format = (int)format;
            o.units_to_metres = unitsToMetres;
            return o;
        }

        /// <summary>Loads a calibration file (format detected by content unless given).</summary>
        public static Rig Load(string path, CalibFormat format = CalibFormat.Auto, double unitsToMetres = 0)
        {
            var o = Options(format, unitsToMetres);
            RigHandle h;
            Native.Check(Native.mvfit_rig_load_opts(out h, Native.Utf8z(path), ref o));
            return new Rig(h);
        }

        public static Rig LoadPair(string intri, string extri, double unitsToMetres = 0)
        {
            var o = Options(CalibFormat.Auto, unitsToMetres);
            RigHandle h;
            Native.Check(Native.mvfit_rig_load_pair(out h, Native.Utf8z(intri), Native.Utf8z(extri), ref o));
            return new Rig(h);
        }

        public void Save(string path, CalibFormat format = CalibFormat.Auto)
        {
            Native.Check(Native.mvfit_rig_save(Handle, Native.Utf8z(path), (int)format));
        }

        public void SavePair(string intri, string extri)
        {
            Native.Check(Native.mvfit_rig_save_pair(Handle, Native.Utf8z(intri), Native.Utf8z(extri)));
        }

        public int NumCameras
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_rig_camera_count(out n, Handle));
                return (int)n.ToUInt64();
            }
        }

        public Camera GetCamera(int index)
        {
            var d = new NativeCameraDesc();
            Native.Check(Native.mvfit_rig_camera(out d, Handle, new UIntPtr((uint)index)));
            return Camera.FromNative(d);
        }

        public int FindCamera(string name)
        {
            UIntPtr i;
            Native.Check(Native.mvfit_rig_find_camera(out i, Handle, Native.Utf8z(name)));
            return (int)i.ToUInt64();
        }

        public double[] CameraCentre(int index)
        {
            var c = new double[3];
            Native.Check(Native.mvfit_rig_camera_centre(c, Handle, new UIntPtr((uint)index)));
            return c;
        }

        /// <summary>Projects [n][x, y, z] points (flattened) to [n][u, v] pixels; NaN
        /// for points behind the camera.</summary>
        public double[] Project(int index, double[] points)
        {
            if (points == null || points.Length % 3 != 0) throw new ArgumentException("points must hold [n][3] values");
            var px = new double[points.Length / 3 * 2];
            Native.Check(Native.mvfit_rig_project(px, null, Handle, new UIntPtr((uint)index), points,
                                                  new UIntPtr((uint)(points.Length / 3))));
            return px;
        }

        /// <summary>Removes lens distortion from [n][u, v] pixels (flattened).</summary>
        public double[] Undistort(int index, double[] pixels, UndistortOutput output)
        {
            if (pixels == null || pixels.Length % 2 != 0) throw new ArgumentException("pixels must hold [n][2] values");
            var o = new double[pixels.Length];
            Native.Check(Native.mvfit_rig_undistort(o, Handle, new UIntPtr((uint)index), pixels,
                                                    new UIntPtr((uint)(pixels.Length / 2)), (int)output));
            return o;
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_camera_desc_init(ref NativeCameraDesc d);
        [DllImport(Lib)] internal static extern int mvfit_rotation_to_matrix([Out] double[] m, double[] r);
        [DllImport(Lib)] internal static extern int mvfit_rotation_from_matrix([Out] double[] r, double[] m);
        [DllImport(Lib)] internal static extern int mvfit_rig_load_options_init(ref NativeRigLoadOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_rig_new(out RigHandle rig, [In] NativeCameraDesc[] cameras, UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_rig_load_opts(out RigHandle rig, byte[] path, ref NativeRigLoadOptions o);
        [DllImport(Lib)] internal static extern int mvfit_rig_load_pair(out RigHandle rig, byte[] intri, byte[] extri, ref NativeRigLoadOptions o);
        [DllImport(Lib)] internal static extern int mvfit_rig_save(RigHandle rig, byte[] path, int format);
        [DllImport(Lib)] internal static extern int mvfit_rig_save_pair(RigHandle rig, byte[] intri, byte[] extri);
        [DllImport(Lib)] internal static extern void mvfit_rig_free(IntPtr rig);
        [DllImport(Lib)] internal static extern int mvfit_rig_camera_count(out UIntPtr n, RigHandle rig);
        [DllImport(Lib)] internal static extern int mvfit_rig_camera(out NativeCameraDesc d, RigHandle rig, UIntPtr index);
        [DllImport(Lib)] internal static extern int mvfit_rig_find_camera(out UIntPtr index, RigHandle rig, byte[] name);
        [DllImport(Lib)] internal static extern int mvfit_rig_camera_centre([Out] double[] c, RigHandle rig, UIntPtr index);
        [DllImport(Lib)] internal static extern int mvfit_rig_project([Out] double[] px, [Out] double[] jac, RigHandle rig,
            UIntPtr index, double[] points, UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_rig_undistort([Out] double[] o, RigHandle rig, UIntPtr index,
            double[] pixels, UIntPtr count, int output);
    }

    /// <summary>Rodrigues vector to/from row-major rotation matrices.</summary>
    public static class Rotation
    {
        public static double[] ToMatrix(double[] rodrigues)
        {
            var m = new double[9];
            Native.Check(Native.mvfit_rotation_to_matrix(m, rodrigues));
            return m;
        }

        public static double[] FromMatrix(double[] matrix)
        {
            var r = new double[3];
            Native.Check(Native.mvfit_rotation_from_matrix(r, matrix));
            return r;
        }
    }
}
