from glob import glob

from setuptools import Extension, find_packages, setup

package_name = 'grasp_similarity'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    ext_modules=[
        Extension('grasp_similarity._ted', ['grasp_similarity/_ted.c'], extra_compile_args=['-O2'])
    ],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='Grasp cell developers',
    maintainer_email='cell@example.org',
    description='Object similarity by medial-axis tree distance: the library of learned objects '
    'and the A/B/C decision.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'object_similarity = grasp_similarity.object_similarity:main',
        ],
    },
)
