from glob import glob

from setuptools import find_packages, setup

package_name = 'grasp_vision'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Grasp cell developers',
    maintainer_email='cell@example.org',
    description='Hand-camera vision from pixels: silhouette, axes, grasp features, medial-axis '
    'tree.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'hand_camera_vision = grasp_vision.hand_camera_vision:main',
            'side_camera_vision = grasp_vision.side_camera_vision:main',
        ],
    },
)
